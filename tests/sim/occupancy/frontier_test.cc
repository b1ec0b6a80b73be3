#include "sim/occupancy/frontier.h"

#include <gtest/gtest.h>

namespace uavrecon::occupancy {
namespace {

// A wall of occupied voxels at i = 5; free space in front of it (i < 5) only where j < 5; the
// rest unknown. The surface continues out of sight at j = 5.
OccupancyGrid HalfSeenWall() {
  OccupancyGrid grid({0, 0, 0}, {10, 10, 10}, 0.1);
  for (int k = 0; k < 10; ++k) {
    for (int j = 0; j < 10; ++j) {
      grid.Set({5, j, k}, VoxelState::kOccupied);
      for (int i = 0; i < 5 && j < 5; ++i) grid.Set({i, j, k}, VoxelState::kFree);
    }
  }
  return grid;
}

TEST(FrontierTest, TheUnknownVoxelsWhereTheSeenSurfaceEndsAreFrontierFacingTheFreeSide) {
  const std::vector<FrontierVoxel> frontier = FindSurfaceFrontier(HalfSeenWall(), {});
  ASSERT_EQ(frontier.size(), 10u);  // (4, 5, k) for every k
  for (const FrontierVoxel& voxel : frontier) {
    EXPECT_EQ(voxel.index.x(), 4);
    EXPECT_EQ(voxel.index.y(), 5);
    EXPECT_TRUE(voxel.free_direction.isApprox(Eigen::Vector3d(0, -1, 0))) << voxel.free_direction.transpose();
  }
  EXPECT_EQ(frontier.front().index.z(), 0);  // grid order
  EXPECT_EQ(frontier.back().index.z(), 9);
}

TEST(FrontierTest, UnknownSpaceBehindTheSurfaceOrFarFromItIsNotFrontier) {
  OccupancyGrid grid = HalfSeenWall();
  // Fully seen: free in front of the whole wall leaves only the voxels behind it unknown.
  for (int k = 0; k < 10; ++k) {
    for (int j = 0; j < 10; ++j) {
      for (int i = 0; i < 5; ++i) grid.Set({i, j, k}, VoxelState::kFree);
    }
  }
  EXPECT_TRUE(FindSurfaceFrontier(grid, {}).empty());
  // Free space with no surface near it is exploration, not coverage.
  OccupancyGrid open({0, 0, 0}, {10, 10, 10}, 0.1);
  for (int i = 0; i < 5; ++i) open.Set({i, 5, 5}, VoxelState::kFree);
  EXPECT_TRUE(FindSurfaceFrontier(open, {}).empty());
}

TEST(FrontierTest, TheRegionLimitsTheSearch) {
  FrontierRegion region;
  region.min_z_m = 0.3;
  region.max_z_m = 0.7;
  EXPECT_EQ(FindSurfaceFrontier(HalfSeenWall(), region).size(), 4u);  // k = 3..6
  region = {};
  region.radius_m = 0.3;  // the wall is at x = 0.45, y = 0.55: 0.71 m from the axis
  EXPECT_TRUE(FindSurfaceFrontier(HalfSeenWall(), region).empty());
}

}  // namespace
}  // namespace uavrecon::occupancy
