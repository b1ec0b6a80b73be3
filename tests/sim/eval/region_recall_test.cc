#include "sim/eval/region_recall.h"

#include <cmath>

#include "gtest/gtest.h"
#include "sim/world/ground_truth.h"
#include "sim/world/shapes.h"

namespace uavrecon::eval {
namespace {

class RegionRecallTest : public ::testing::Test {
 protected:
  RegionRecallTest() {
    uavrecon::v1::CylinderSpec cylinder;
    cylinder.set_radius_m(1.0);
    cylinder.set_height_m(4.5);
    samples_ = world::SampleMeshSurface(world::CylinderMesh(cylinder, 1.0), 400.0, 1);
    // An independent sample of the same surface is a complete reconstruction.
    complete_ = world::SampleMeshSurface(world::CylinderMesh(cylinder, 1.0), 300.0, 2).points_m;
  }
  absl::StatusOr<std::vector<RegionRecall>> Regions(const std::vector<Eigen::Vector3f>& cloud, int bands) const {
    return RecallByRegion(cloud, samples_.points_m, samples_.normals, 0.10, bands);
  }
  world::SurfaceSamples samples_;
  std::vector<Eigen::Vector3f> complete_;
};

TEST_F(RegionRecallTest, CylinderSplitsIntoItsTopAndEqualSideBands) {
  auto regions = Regions(complete_, 3);
  ASSERT_TRUE(regions.ok()) << regions.status();
  ASSERT_EQ(regions->size(), 4u);  // top + 3 bands; the bottom disk is not sampled
  EXPECT_EQ((*regions)[0].region, "top");
  EXPECT_EQ((*regions)[1].region, "sides z in [0.00, 1.50) m");
  EXPECT_EQ((*regions)[3].region, "sides z in [3.00, 4.50) m");
  int64_t total = 0;
  double shares = 0;
  for (const RegionRecall& r : *regions) {
    total += r.samples;
    shares += r.share;
    EXPECT_GT(r.recall, 0.99) << r.region;
  }
  EXPECT_EQ(total, static_cast<int64_t>(samples_.points_m.size()));
  EXPECT_NEAR(shares, 1.0, 1e-12);
  // Area shares: the top disk is pi / (pi + 2 pi 4.5) = 1 / 10 of the surface.
  EXPECT_NEAR((*regions)[0].share, 0.1, 0.01);
}

TEST_F(RegionRecallTest, AMissingTopAndLowerWallShowInTheirRegionsOnly) {
  std::vector<Eigen::Vector3f> cloud;
  for (const Eigen::Vector3f& p : complete_) {
    if (p.z() > 1.7 && p.z() < 4.3) cloud.push_back(p);  // no top, no wall below 1.7 m
  }
  auto regions = Regions(cloud, 3);
  ASSERT_TRUE(regions.ok());
  EXPECT_LT((*regions)[0].recall, 0.01);                   // top
  EXPECT_LT((*regions)[1].recall, 0.01);                   // 0-1.5 m: 0.2 m below the cloud
  // 1.5-3 m: covered from 1.6 m up, less where the sparser cloud leaves the edge thin.
  EXPECT_NEAR((*regions)[2].recall, (3.0 - 1.6) / 1.5, 0.04);
  EXPECT_GT((*regions)[3].recall, 0.9);                    // 3-4.5 m, less its top 10 cm band
}

TEST_F(RegionRecallTest, EmptyCloudHasZeroRecallEverywhere) {
  auto regions = Regions({}, 2);
  ASSERT_TRUE(regions.ok());
  for (const RegionRecall& r : *regions) EXPECT_EQ(r.recall, 0.0);
}

TEST_F(RegionRecallTest, RefusesMismatchedNormalsAndBadSettings) {
  std::vector<Eigen::Vector3f> fewer(samples_.normals.begin(), samples_.normals.end() - 1);
  EXPECT_EQ(RecallByRegion(complete_, samples_.points_m, fewer, 0.1, 3).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(RecallByRegion(complete_, samples_.points_m, samples_.normals, 0.0, 3).status().code(),
            absl::StatusCode::kInvalidArgument);
  auto no_bands = RecallByRegion(complete_, samples_.points_m, samples_.normals, 0.1, 0);
  EXPECT_EQ(no_bands.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(no_bands.status().message(), "side_bands must be >= 1, got 0");
}

}  // namespace
}  // namespace uavrecon::eval
