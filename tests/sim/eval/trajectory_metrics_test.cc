#include "sim/eval/trajectory_metrics.h"

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "gtest/gtest.h"

namespace uavrecon::eval {
namespace {

std::vector<Eigen::Vector3d> Helix(int n) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    const double t = 0.1 * i;
    points.emplace_back(4 * std::cos(0.2 * t), 4 * std::sin(0.2 * t), 0.5 + 0.05 * t);
  }
  return points;
}

TEST(TrajectoryMetricsTest, IdenticalTrajectoriesHaveZeroError) {
  const auto truth = Helix(300);
  const AteResult r = AbsoluteTrajectoryError(truth, truth);
  EXPECT_EQ(r.pairs, 300);
  EXPECT_NEAR(r.rmse_raw_m, 0.0, 1e-12);
  EXPECT_NEAR(r.rmse_aligned_m, 0.0, 1e-9);
}

TEST(TrajectoryMetricsTest, RigidOffsetCountsRawButNotAligned) {
  const auto truth = Helix(300);
  const Eigen::Isometry3d motion(Eigen::Translation3d(0.1, 0, 0) * Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitZ()));
  std::vector<Eigen::Vector3d> estimated;
  for (const auto& p : truth) estimated.push_back(motion * p);
  const AteResult r = AbsoluteTrajectoryError(estimated, truth);
  EXPECT_GT(r.rmse_raw_m, 0.1);
  EXPECT_NEAR(r.rmse_aligned_m, 0.0, 1e-9);
}

TEST(TrajectoryMetricsTest, IsotropicNoiseGivesItsRms) {
  const auto truth = Helix(5000);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector3d> estimated;
  for (const auto& p : truth) estimated.push_back(p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  const AteResult r = AbsoluteTrajectoryError(estimated, truth);
  EXPECT_NEAR(r.rmse_raw_m, 0.01 * std::sqrt(3.0), 5e-4);
  EXPECT_LE(r.rmse_aligned_m, r.rmse_raw_m);
}

TEST(TrajectoryMetricsTest, EmptyInputGivesZeros) {
  const AteResult r = AbsoluteTrajectoryError({}, {});
  EXPECT_EQ(r.pairs, 0);
  EXPECT_EQ(r.rmse_raw_m, 0.0);
}

}  // namespace
}  // namespace uavrecon::eval
