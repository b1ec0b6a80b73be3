#include "sim/occupancy/view_gain.h"

#include <gtest/gtest.h>

namespace uavrecon::occupancy {
namespace {

geometry::StereoCameraModel Camera() {
  geometry::StereoCameraModel camera;
  camera.width_px = 640;
  camera.height_px = 480;
  camera.fx_px = camera.fy_px = 381.36;
  camera.cx_px = 319.5;
  camera.cy_px = 239.5;
  camera.baseline_m = 0.11;
  return camera;
}

// Left camera at `eye` looking along world +x.
Eigen::Isometry3d LookingAlongX(const Eigen::Vector3d& eye) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = eye;
  return T;
}

FrontierVoxel Facing(const OccupancyGrid& grid, const Eigen::Vector3i& index, const Eigen::Vector3d& direction) {
  FrontierVoxel voxel;
  voxel.index = index;
  voxel.centre_m = grid.Centre_m(index);
  voxel.free_direction = direction.normalized();
  return voxel;
}

TEST(ViewGainTest, CountsOnlyVoxelsInRangeInViewFacingTheCameraAndNotOccluded) {
  OccupancyGrid grid({0, -2, -2}, {60, 40, 40}, 0.1);
  const Eigen::Vector3d back(-1, 0, 0);
  std::vector<FrontierVoxel> frontier = {
      Facing(grid, {30, 20, 20}, back),                       // 0: 3 m ahead, facing: seen
      Facing(grid, {55, 20, 20}, back),                       // 1: 5.5 m ahead: beyond range
      Facing(grid, {30, 20, 20}, Eigen::Vector3d(1, 0, 0)),   // 2: faces away
      Facing(grid, {30, 20, 20}, Eigen::Vector3d(-0.2, 1, 0)),  // 3: grazing (79 deg)
      Facing(grid, {3, 20, 20}, back),                        // 4: 0.3 m: too close
      Facing(grid, {20, 39, 20}, back),                       // 5: 1.9 m sideways at 2 m: outside the image
      Facing(grid, {30, 25, 20}, back),                       // 6: behind the occupied voxel set below
  };
  grid.Set({15, 23, 20}, VoxelState::kOccupied);  // on the line of sight to voxel 6
  const std::vector<int> visible =
      VisibleFrontier(grid, frontier, Camera(), LookingAlongX({0.05, 0.05, 0.05}), ViewGainOptions{});
  EXPECT_EQ(visible, std::vector<int>({0}));
  // Without the occluder voxel 6 is seen too.
  grid.Set({15, 23, 20}, VoxelState::kFree);
  EXPECT_EQ(VisibleFrontier(grid, frontier, Camera(), LookingAlongX({0.05, 0.05, 0.05}), ViewGainOptions{}),
            std::vector<int>({0, 6}));
}

TEST(ViewGainTest, CloseStructureShareCountsTheImageCellsCloseVoxelsCover) {
  // A wall 2.05 m ahead, 2 m wide and 1.5 m tall (one voxel thick): 372 of 640 pixels across
  // and 279 of 480 up, 34% of the image, a little more in whole 20-pixel cells.
  OccupancyGrid grid({0, -2, -2}, {60, 40, 40}, 0.1);
  for (int j = 10; j < 30; ++j) {
    for (int k = 12; k < 27; ++k) grid.Set({20, j, k}, VoxelState::kOccupied);
  }
  const std::vector<Eigen::Vector3d> occupied = OccupiedCentres(grid);
  ASSERT_EQ(occupied.size(), 300u);
  const double share = CloseStructureShare(occupied, 0.1, Camera(), LookingAlongX({0.0, 0.0, 0.0}), 4.4);
  EXPECT_GT(share, 0.33);
  EXPECT_LT(share, 0.42);
  // Beyond the close range it counts for nothing; behind the camera neither.
  EXPECT_EQ(CloseStructureShare(occupied, 0.1, Camera(), LookingAlongX({0.0, 0.0, 0.0}), 1.9), 0.0);
  EXPECT_EQ(CloseStructureShare(occupied, 0.1, Camera(), LookingAlongX({4.0, 0.0, 0.0}), 4.4), 0.0);
}

}  // namespace
}  // namespace uavrecon::occupancy
