#include "sim/occupancy/occupancy_map.h"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace uavrecon::occupancy {
namespace {

using ::testing::HasSubstr;

geometry::StereoCameraModel SmallCamera() {
  geometry::StereoCameraModel camera;
  camera.width_px = 64;
  camera.height_px = 48;
  camera.fx_px = camera.fy_px = 38.0;
  camera.cx_px = 31.5;
  camera.cy_px = 23.5;
  camera.baseline_m = 0.11;
  return camera;
}

// The camera at the origin looking along world +x (optical z = world x, optical x = -world y,
// optical y = -world z).
Eigen::Isometry3d LookingAlongX() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return T;
}

TEST(OccupancyMapTest, AWallAtThreeMetresIsOccupiedWithFreeSpaceBeforeItAndUnknownBehind) {
  OccupancyOptions options;
  options.pixel_step = 2;
  auto map = OccupancyMap::Create(options, SmallCamera()).value();
  const cv::Mat depth(48, 64, CV_32FC1, cv::Scalar(3.05f));
  ASSERT_TRUE(map->InsertDepth(depth, LookingAlongX()).ok());
  EXPECT_EQ(map->inserted_frames(), 1);
  const OccupancyGrid grid = map->Snapshot({-0.5, -0.5, -0.5}, {4.5, 0.5, 0.5});
  auto at = [&](double x) { return grid.At(grid.IndexOf({x, 0.05, 0.05})); };
  EXPECT_EQ(at(1.05), VoxelState::kFree);
  EXPECT_EQ(at(2.55), VoxelState::kFree);
  EXPECT_EQ(at(3.05), VoxelState::kOccupied);
  EXPECT_EQ(at(3.55), VoxelState::kUnknown);
  EXPECT_EQ(at(-0.45), VoxelState::kUnknown);
  EXPECT_GT(grid.Count(VoxelState::kFree), 0);
  EXPECT_GT(map->leaf_count(), 0);
}

TEST(OccupancyMapTest, DepthBeyondTheMaximumRangeOnlyClearsSpace) {
  OccupancyOptions options;
  options.max_range_m = 2.0;
  options.pixel_step = 2;
  auto map = OccupancyMap::Create(options, SmallCamera()).value();
  const cv::Mat depth(48, 64, CV_32FC1, cv::Scalar(3.05f));
  ASSERT_TRUE(map->InsertDepth(depth, LookingAlongX()).ok());
  const OccupancyGrid grid = map->Snapshot({-0.5, -0.5, -0.5}, {4.5, 0.5, 0.5});
  EXPECT_EQ(grid.Count(VoxelState::kOccupied), 0);
  EXPECT_EQ(grid.At(grid.IndexOf({1.55, 0.05, 0.05})), VoxelState::kFree);
  EXPECT_EQ(grid.At(grid.IndexOf({3.05, 0.05, 0.05})), VoxelState::kUnknown);
}

TEST(OccupancyMapTest, BadDepthMapsAndPosesAreRefusedAndChangeNothing) {
  auto map = OccupancyMap::Create({}, SmallCamera()).value();
  cv::Mat depth(48, 64, CV_32FC1, cv::Scalar(2.0f));
  depth.at<float>(4, 4) = -1.0f;  // a sampled pixel (pixel_step 8 samples 4, 12, ...)
  absl::Status status = map->InsertDepth(depth, LookingAlongX());
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("pixel (4, 4)"));
  depth.at<float>(4, 4) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(map->InsertDepth(depth, LookingAlongX()).ok());
  EXPECT_THAT(map->InsertDepth(cv::Mat(48, 64, CV_16UC1, cv::Scalar(0)), LookingAlongX()).message(),
              HasSubstr("CV_32FC1 of 64x48"));
  Eigen::Isometry3d bad = LookingAlongX();
  bad.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(map->InsertDepth(cv::Mat(48, 64, CV_32FC1, cv::Scalar(2.0f)), bad).ok());
  EXPECT_EQ(map->inserted_frames(), 0);
  EXPECT_EQ(map->Snapshot({-1, -1, -1}, {4, 1, 1}).Count(VoxelState::kUnknown), 50 * 20 * 20);
  // No depth at all is not an error, and changes nothing.
  EXPECT_TRUE(map->InsertDepth(cv::Mat(48, 64, CV_32FC1, cv::Scalar(0.0f)), LookingAlongX()).ok());
  EXPECT_EQ(map->inserted_frames(), 0);
}

TEST(OccupancyMapTest, OptionsOutOfRangeAreNamed) {
  OccupancyOptions options;
  options.resolution_m = 0;
  EXPECT_THAT(ValidateOccupancyOptions(options).message(), HasSubstr("resolution_m"));
  options = {};
  options.max_range_m = 0.05;
  EXPECT_THAT(ValidateOccupancyOptions(options).message(), HasSubstr("max_range_m"));
  options = {};
  options.pixel_step = 0;
  EXPECT_THAT(ValidateOccupancyOptions(options).message(), HasSubstr("pixel_step"));
  EXPECT_FALSE(OccupancyMap::Create({}, geometry::StereoCameraModel{}).ok());
}

TEST(OccupancyGridTest, BlockedSeesOccupiedVoxelsBetweenButNotTheTarget) {
  OccupancyGrid grid({0, 0, 0}, {10, 10, 10}, 0.1);
  grid.Set({5, 5, 5}, VoxelState::kOccupied);
  EXPECT_TRUE(grid.Blocked({0.05, 0.55, 0.55}, {0.95, 0.55, 0.55}));
  EXPECT_FALSE(grid.Blocked({0.05, 0.55, 0.55}, {0.55, 0.55, 0.55}));  // the target itself
  EXPECT_FALSE(grid.Blocked({0.05, 0.05, 0.55}, {0.95, 0.05, 0.55}));  // passes beside it
  // A diagonal through the occupied voxel's corner region, both directions.
  EXPECT_TRUE(grid.Blocked({0.05, 0.05, 0.05}, {0.95, 0.95, 0.95}));
  EXPECT_TRUE(grid.Blocked({0.95, 0.95, 0.95}, {0.05, 0.05, 0.05}));
  // From outside the box in: outside reads unknown, never blocking.
  EXPECT_TRUE(grid.Blocked({-2.0, 0.55, 0.55}, {0.95, 0.55, 0.55}));
  EXPECT_FALSE(grid.Blocked({-2.0, 0.15, 0.55}, {0.95, 0.15, 0.55}));
}

TEST(OccupancyGridTest, IndicesAndCentresAgree) {
  OccupancyGrid grid({-1, -1, 0}, {20, 20, 10}, 0.1);
  const Eigen::Vector3i index = grid.IndexOf({0.07, -0.93, 0.51});
  EXPECT_EQ(index, Eigen::Vector3i(10, 0, 5));
  EXPECT_TRUE(grid.Centre_m(index).isApprox(Eigen::Vector3d(0.05, -0.95, 0.55)));
  EXPECT_FALSE(grid.Contains({20, 0, 0}));
  EXPECT_EQ(grid.At({-1, 0, 0}), VoxelState::kUnknown);
}

}  // namespace
}  // namespace uavrecon::occupancy
