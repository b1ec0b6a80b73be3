#include "sim/eval/icp_fitness.h"

#include <Eigen/Geometry>

#include "gtest/gtest.h"
#include "sim/world/ground_truth.h"
#include "sim/world/shapes.h"

namespace uavrecon::eval {
namespace {

std::vector<Eigen::Vector3f> CylinderCloud(double density, uint64_t seed) {
  uavrecon::v1::CylinderSpec c;
  c.set_radius_m(1.0);
  c.set_height_m(4.5);
  return world::SampleMeshSurface(world::CylinderMesh(c, 1.0), density, seed).points_m;
}

TEST(IcpFitnessTest, MisalignedCopyIsRecoveredWithFullFitness) {
  const auto reference = CylinderCloud(200, 1);
  const Eigen::Affine3f motion = Eigen::Translation3f(0.05f, -0.03f, 0.04f) *
                                 Eigen::AngleAxisf(0.03f, Eigen::Vector3f::UnitZ());
  std::vector<Eigen::Vector3f> source;
  for (const auto& p : reference) source.push_back(motion * p);
  auto result = CompareClouds(source, reference, 0.05);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_TRUE(result->converged);
  EXPECT_GT(result->fitness, 0.99);
  EXPECT_LT(result->pcl_mean_squared_distance_m2, 1e-4);
  // Before alignment the overlap is far from complete.
  EXPECT_LT(OverlapFraction(source, reference, 0.02), 0.6);
}

TEST(IcpFitnessTest, HalfCloudCoversHalfTheReference) {
  const auto reference = CylinderCloud(200, 2);
  std::vector<Eigen::Vector3f> lower;
  for (const auto& p : CylinderCloud(200, 3)) if (p.z() < 2.25f) lower.push_back(p);
  auto result = CompareClouds(lower, reference, 0.10);
  ASSERT_TRUE(result.ok());
  const double expected = (2 * M_PI * 2.35) / (2 * M_PI * 4.5 + M_PI);
  EXPECT_NEAR(result->fitness, expected, 0.03);
}

TEST(IcpFitnessTest, TooFewPointsOrBadDistanceIsInvalidArgument) {
  const auto reference = CylinderCloud(10, 4);
  EXPECT_EQ(CompareClouds({}, reference, 0.1).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(CompareClouds(reference, reference, 0.0).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace uavrecon::eval
