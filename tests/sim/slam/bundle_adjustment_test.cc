// The bundle adjustment solver on synthetic problems with known truth: keyframes on an arc
// around a patch of points at stereo range, as in local BA on the reference cylinder.
#include "sim/slam/bundle_adjustment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "gtest/gtest.h"

namespace uavrecon::slam {
namespace {

// The default camera: 640x480, 80 degrees horizontal field of view (f = 320 / tan 40 deg),
// 11 cm baseline.
StereoCameraModel Camera() { return {640, 480, 381.4, 381.4, 319.5, 239.5, 0.11}; }

struct Truth {
  std::vector<Eigen::Isometry3d> T_camera_world;
  std::vector<Eigen::Vector3d> points_world;
};

// `poses` cameras at 4 m from the z axis, 0.15 rad apart, looking at it; `points` on the
// cylinder of radius 1.5 m facing them.
Truth MakeTruth(int poses, int points, std::mt19937* rng) {
  Truth truth;
  for (int i = 0; i < poses; ++i) {
    const double angle = 0.15 * i;
    const Eigen::Vector3d position(4 * std::cos(angle), 4 * std::sin(angle), 1.0 + 0.1 * i);
    const Eigen::Vector3d z = Eigen::Vector3d(-position.x(), -position.y(), 0).normalized();
    const Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(z).normalized() * -1.0;
    Eigen::Matrix3d R_world_camera;
    R_world_camera << x, z.cross(x), z;
    Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
    T_world_camera.linear() = R_world_camera;
    T_world_camera.translation() = position;
    truth.T_camera_world.push_back(T_world_camera.inverse());
  }
  std::uniform_real_distribution<double> angle(-0.4, 1.0), height(0.3, 2.2);
  for (int k = 0; k < points; ++k) {
    const double a = angle(*rng);
    truth.points_world.emplace_back(1.5 * std::cos(a), 1.5 * std::sin(a), height(*rng));
  }
  return truth;
}

// Observations of every point in front of and inside the image of every camera, with
// Gaussian pixel noise; stereo unless `monocular`. Pose 0 is fixed.
BundleProblem Observe(const Truth& truth, double noise_px, bool monocular, std::mt19937* rng) {
  const StereoCameraModel camera = Camera();
  std::normal_distribution<double> noise(0.0, noise_px);
  BundleProblem problem;
  problem.T_camera_world = truth.T_camera_world;
  problem.pose_fixed.assign(truth.T_camera_world.size(), 0);
  problem.pose_fixed[0] = 1;
  problem.points_world = truth.points_world;
  for (size_t p = 0; p < truth.points_world.size(); ++p) {
    for (size_t i = 0; i < truth.T_camera_world.size(); ++i) {
      const Eigen::Vector3d pc = truth.T_camera_world[i] * truth.points_world[p];
      if (pc.z() < 0.5) continue;
      const double u = camera.fx_px * pc.x() / pc.z() + camera.cx_px;
      const double v = camera.fy_px * pc.y() / pc.z() + camera.cy_px;
      if (u < 0 || u >= camera.width_px || v < 0 || v >= camera.height_px) continue;
      const double ur = u - camera.bf() / pc.z();
      problem.observations.push_back({static_cast<int>(i), static_cast<int>(p), u + noise(*rng),
                                      v + noise(*rng), monocular ? -1.0 : ur + noise(*rng), 1.0});
    }
  }
  return problem;
}

// Moves every free pose by about 1 cm and 0.005 rad and every point by about 3 cm.
void Perturb(std::mt19937* rng, BundleProblem* problem) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (size_t i = 0; i < problem->T_camera_world.size(); ++i) {
    if (problem->pose_fixed[i]) continue;
    const double delta[6] = {0.005 * n(*rng), 0.005 * n(*rng), 0.005 * n(*rng),
                             0.01 * n(*rng),  0.01 * n(*rng),  0.01 * n(*rng)};
    Eigen::Isometry3d inc = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d aa(delta[0], delta[1], delta[2]);
    inc.linear() = Eigen::AngleAxisd(aa.norm(), aa.normalized()).toRotationMatrix();
    inc.translation() = Eigen::Vector3d(delta[3], delta[4], delta[5]);
    problem->T_camera_world[i] = inc * problem->T_camera_world[i];
  }
  for (auto& p : problem->points_world) p += 0.03 * Eigen::Vector3d(n(*rng), n(*rng), n(*rng));
}

double WorstPositionError_m(const Truth& truth, const BundleProblem& problem) {
  double worst = 0;
  for (size_t i = 0; i < truth.T_camera_world.size(); ++i) {
    const Eigen::Vector3d a = truth.T_camera_world[i].inverse().translation();
    const Eigen::Vector3d b = problem.T_camera_world[i].inverse().translation();
    worst = std::max(worst, (a - b).norm());
  }
  return worst;
}

double MedianPointError_m(const Truth& truth, const BundleProblem& problem) {
  std::vector<double> e;
  for (size_t p = 0; p < truth.points_world.size(); ++p) {
    e.push_back((truth.points_world[p] - problem.points_world[p]).norm());
  }
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return e[e.size() / 2];
}

// The start of every test: a truth, its observations with `fixed` poses held, perturbed.
struct Case {
  Truth truth;
  BundleProblem problem;
};

Case MakeCase(unsigned seed, int poses, int points, double noise_px, bool monocular = false,
              const std::vector<int>& fixed = {0}) {
  std::mt19937 rng(seed);
  Case c;
  c.truth = MakeTruth(poses, points, &rng);
  c.problem = Observe(c.truth, noise_px, monocular, &rng);
  for (int i : fixed) c.problem.pose_fixed[i] = 1;
  Perturb(&rng, &c.problem);
  return c;
}

TEST(BundleAdjustmentTest, RecoversTheTruthFromExactObservations) {
  Case c = MakeCase(1, 8, 300, 0.0);
  const Truth& truth = c.truth;
  BundleProblem& problem = c.problem;
  const BundleSolveSummary summary = SolveBundleAdjustment(Camera(), 20, &problem);
  EXPECT_GT(summary.initial_cost, 1e3);
  EXPECT_LT(summary.final_cost, 1e-8);
  EXPECT_LT(WorstPositionError_m(truth, problem), 1e-6);
  EXPECT_LT(MedianPointError_m(truth, problem), 1e-6);
}

// Local BA runs 5 iterations (ORB-SLAM2's first pass): from errors of a centimetre they reach
// the minimum the noise allows.
TEST(BundleAdjustmentTest, FiveIterationsReachTheMinimumTheNoiseAllows) {
  Case c = MakeCase(2, 11, 800, 0.5);
  const Truth& truth = c.truth;
  BundleProblem& problem = c.problem;
  BundleProblem converged = problem;
  const BundleSolveSummary reference = SolveBundleAdjustment(Camera(), 50, &converged);
  const BundleSolveSummary summary = SolveBundleAdjustment(Camera(), 5, &problem);
  EXPECT_LE(summary.iterations, 5);
  EXPECT_LE(summary.final_cost, 1.001 * reference.final_cost);
  // Expected cost of pure noise: 0.25 for each of u and v (sigma 0.5 px) and 0.5 for the
  // disparity (two noisy coordinates) per observation, less what the parameters absorb.
  EXPECT_LT(summary.final_cost, 1.0 * problem.observations.size());
  EXPECT_GT(summary.final_cost, 0.8 * problem.observations.size());
  EXPECT_LT(WorstPositionError_m(truth, problem), 0.01);
  EXPECT_LT(MedianPointError_m(truth, problem), 0.005);
}

TEST(BundleAdjustmentTest, FixedPosesDoNotMove) {
  Case c = MakeCase(3, 6, 200, 0.5, false, {0, 3});
  BundleProblem& problem = c.problem;
  const Eigen::Isometry3d fixed0 = problem.T_camera_world[0], fixed3 = problem.T_camera_world[3];
  SolveBundleAdjustment(Camera(), 10, &problem);
  EXPECT_EQ(problem.T_camera_world[0].matrix(), fixed0.matrix());
  EXPECT_EQ(problem.T_camera_world[3].matrix(), fixed3.matrix());
}

TEST(BundleAdjustmentTest, MonocularObservationsAloneConvergeWithTwoFixedPoses) {
  Case c = MakeCase(4, 8, 300, 0.0, true, {0, 1});
  const Truth& truth = c.truth;
  BundleProblem& problem = c.problem;
  SolveBundleAdjustment(Camera(), 30, &problem);
  EXPECT_LT(WorstPositionError_m(truth, problem), 1e-4);
  EXPECT_LT(MedianPointError_m(truth, problem), 1e-4);
}

// 5% of the observations 30 px off (wrong matches): the poses end about where the clean
// observations put them.
TEST(BundleAdjustmentTest, HuberLossKeepsGrossOutliersFromPullingThePoses) {
  Case c = MakeCase(5, 8, 400, 0.5);
  BundleProblem corrupted = c.problem;
  for (size_t k = 0; k < corrupted.observations.size(); k += 20) {
    corrupted.observations[k].u_px += 30;
    corrupted.observations[k].u_right_px += 30;
  }
  SolveBundleAdjustment(Camera(), 10, &c.problem);
  SolveBundleAdjustment(Camera(), 10, &corrupted);
  const double clean_m = WorstPositionError_m(c.truth, c.problem);
  const double corrupted_m = WorstPositionError_m(c.truth, corrupted);
  printf("worst pose error: clean %.4f m, with outliers %.4f m\n", clean_m, corrupted_m);
  EXPECT_LT(corrupted_m, clean_m + 0.005);
  EXPECT_LT(corrupted_m, 0.02);
}

TEST(BundleAdjustmentTest, SameProblemGivesTheSameResultBitForBit) {
  Case c = MakeCase(6, 8, 300, 0.5);
  BundleProblem& a = c.problem;
  BundleProblem b = a;
  SolveBundleAdjustment(Camera(), 5, &a);
  SolveBundleAdjustment(Camera(), 5, &b);
  for (size_t i = 0; i < a.T_camera_world.size(); ++i) {
    EXPECT_EQ(a.T_camera_world[i].matrix(), b.T_camera_world[i].matrix());
  }
  for (size_t p = 0; p < a.points_world.size(); ++p) EXPECT_EQ(a.points_world[p], b.points_world[p]);
}

TEST(BundleAdjustmentTest, PointsBehindACameraAddNoCostAndDoNotBreakTheSolve) {
  Case c = MakeCase(7, 6, 200, 0.5);
  BundleProblem& problem = c.problem;
  // A point behind camera 2, observed by it alone.
  problem.points_world.push_back(problem.T_camera_world[2].inverse() * Eigen::Vector3d(0, 0, -3));
  problem.observations.push_back({2, static_cast<int>(problem.points_world.size()) - 1, 320, 240, 300, 1});
  const BundleSolveSummary summary = SolveBundleAdjustment(Camera(), 5, &problem);
  EXPECT_TRUE(std::isfinite(summary.final_cost));
  EXPECT_LE(summary.final_cost, summary.initial_cost);
  for (const auto& T : problem.T_camera_world) EXPECT_TRUE(T.matrix().allFinite());
  for (const auto& p : problem.points_world) EXPECT_TRUE(p.allFinite());
}

TEST(BundleAdjustmentTest, ProblemsWithoutFreePosesOrObservationsAreLeftAlone) {
  std::mt19937 rng(8);
  const Truth truth = MakeTruth(4, 50, &rng);
  BundleProblem empty = Observe(truth, 0.5, false, &rng);
  empty.observations.clear();
  const BundleProblem before = empty;
  EXPECT_EQ(SolveBundleAdjustment(Camera(), 5, &empty).iterations, 0);
  EXPECT_EQ(empty.points_world, before.points_world);

  // All poses fixed: only the points move, and the cost still falls.
  BundleProblem points_only = Observe(truth, 0.5, false, &rng);
  points_only.pose_fixed.assign(points_only.T_camera_world.size(), 1);
  for (auto& p : points_only.points_world) p += Eigen::Vector3d(0.02, -0.01, 0.01);
  const BundleSolveSummary summary = SolveBundleAdjustment(Camera(), 5, &points_only);
  EXPECT_LT(summary.final_cost, 0.1 * summary.initial_cost);
  for (size_t i = 0; i < truth.T_camera_world.size(); ++i) {
    EXPECT_EQ(points_only.T_camera_world[i].matrix(), truth.T_camera_world[i].matrix());
  }
}

}  // namespace
}  // namespace uavrecon::slam
