#include "sim/eval/surface_metrics.h"

#include <cmath>
#include <random>

#include "gtest/gtest.h"
#include "sim/world/ground_truth.h"
#include "sim/world/shapes.h"

namespace uavrecon::eval {
namespace {

class SurfaceMetricsTest : public ::testing::Test {
 protected:
  SurfaceMetricsTest() {
    cylinder_.set_radius_m(1.0);
    cylinder_.set_height_m(4.5);
    samples_ = world::SampleMeshSurface(world::CylinderMesh(cylinder_, 1.0), 400.0, 1).points_m;
  }
  SurfaceMetrics Metrics() const {
    return SurfaceMetrics(samples_, [this](const Eigen::Vector3d& p) { return world::CylinderDistance_m(cylinder_, p); },
                          0.10, 0.05);
  }
  uavrecon::v1::CylinderSpec cylinder_;
  std::vector<Eigen::Vector3f> samples_;
};

TEST_F(SurfaceMetricsTest, PerfectCloudScoresOne) {
  // An independent, sparser sample of the same surface: every ground-truth sample has a
  // reconstructed point within 10 cm at 100 points per square metre (spacing ~10 cm / sqrt 2).
  const auto cloud = world::SampleMeshSurface(world::CylinderMesh(cylinder_, 1.0), 300.0, 2).points_m;
  const SurfaceScores s = Metrics().Evaluate(cloud);
  EXPECT_NEAR(s.precision, 1.0, 1e-12);
  EXPECT_GT(s.recall, 0.995);
  EXPECT_NEAR(s.f_score, 2 * s.recall / (1 + s.recall), 1e-12);
}

TEST_F(SurfaceMetricsTest, HalfTheWallGivesHalfTheWallRecall) {
  std::vector<Eigen::Vector3f> cloud;
  for (const auto& p : samples_) if (p.z() < 2.25) cloud.push_back(p);
  const SurfaceScores s = Metrics().Evaluate(cloud);
  // Wall below 2.25 m (+10 cm band) over wall + top area.
  const double expected = (2 * M_PI * 2.35) / (2 * M_PI * 4.5 + M_PI);
  EXPECT_NEAR(s.recall, expected, 0.01);
  EXPECT_NEAR(s.precision, 1.0, 1e-12);
}

TEST_F(SurfaceMetricsTest, DisplacedCloudHasNeitherPrecisionNorRecall) {
  std::vector<Eigen::Vector3f> cloud;
  for (const auto& p : samples_) {
    if (p.z() > 4.5f - 1e-4f) continue;  // wall samples only: moved 20 cm out radially
    Eigen::Vector3f radial(p.x(), p.y(), 0);
    cloud.push_back(p + 0.2f * radial.normalized());
  }
  const SurfaceScores s = Metrics().Evaluate(cloud);
  EXPECT_LT(s.precision, 0.002);  // only those just below the rim are within 5 cm of the top
  EXPECT_LT(s.recall, 0.01);
}

TEST_F(SurfaceMetricsTest, GaussianNoisePrecisionMatchesTheNormalDistribution) {
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  std::vector<Eigen::Vector3f> cloud;
  for (size_t i = 0; i < samples_.size(); i += 2) {
    const auto& p = samples_[i];
    if (p.z() > 4.4f || p.z() < 0.1f) continue;  // wall only: the normal is radial
    Eigen::Vector3f radial(p.x(), p.y(), 0);
    cloud.push_back(p + noise(rng) * radial.normalized());
  }
  // P(|N(0, 0.02)| <= 0.05) = erf(2.5 / sqrt 2) = 0.9876.
  EXPECT_NEAR(Metrics().Evaluate(cloud).precision, 0.9876, 0.006);
}

// Issue 22: scoring against a few million samples takes seconds, so a mission's cancel is
// polled during it; an unfired check changes nothing.
TEST_F(SurfaceMetricsTest, ACancelCheckStopsScoringAndAnUnfiredOneChangesNothing) {
  const auto cloud = world::SampleMeshSurface(world::CylinderMesh(cylinder_, 1.0), 300.0, 2).points_m;
  const SurfaceScores full = Metrics().Evaluate(cloud);
  size_t polls = 0;
  const SurfaceScores unfired = Metrics().Evaluate(cloud, [&polls] {
    ++polls;
    return false;
  });
  EXPECT_EQ(unfired.recall, full.recall);
  EXPECT_EQ(unfired.precision, full.precision);
  EXPECT_EQ(polls, (samples_.size() + 4095) / 4096) << "every 4096 ground-truth samples";
  const SurfaceScores stopped = Metrics().Evaluate(cloud, [] { return true; });
  EXPECT_LT(stopped.recall, 0.01 * full.recall) << "stopped before the first sample";
}

TEST_F(SurfaceMetricsTest, EmptyCloudScoresZero) {
  const SurfaceScores s = Metrics().Evaluate({});
  EXPECT_EQ(s.points, 0);
  EXPECT_EQ(s.recall, 0.0);
  EXPECT_EQ(s.precision, 0.0);
  EXPECT_EQ(s.f_score, 0.0);
}

}  // namespace
}  // namespace uavrecon::eval
