#include "sim/planner/coverage_views.h"

#include <cmath>
#include <numbers>
#include <numeric>
#include <variant>

#include <gtest/gtest.h>

#include "sim/geometry/pose.h"
#include "tests/sim/planner/view_helpers.h"

namespace uavrecon::planner {
namespace {

constexpr double kPi = std::numbers::pi;

CoverageView CylinderView(double theta_rad, double z_m, std::vector<int> visible, double radius_m = 4.0) {
  return test_views::ViewOn(radius_m, theta_rad, z_m, 0.0, false, std::move(visible));
}

std::vector<int> Range(int begin, int end) {
  std::vector<int> out(end - begin);
  std::iota(out.begin(), out.end(), begin);
  return out;
}

CoverageSelectionOptions Options() {
  CoverageSelectionOptions options;
  options.max_views = 6;
  options.min_gain_voxels = 30;
  options.cost_offset_s = 10.0;
  options.polar_radius_m = 4.0;
  options.limits.angular_velocity_rad_s = 0.2;
  options.limits.vertical_velocity_m_s = 0.2;
  options.limits.pitch_rate_rad_s = 0.2;
  options.limits.horizontal_velocity_m_s = 0.8;
  return options;
}

TEST(CoverageViewsTest, GreedyPicksNewSurfaceOnceAndStopsBelowTheMinimumGain) {
  const CoverageView from = CylinderView(0.0, 1.0, {});
  const std::vector<CoverageView> candidates = {
      CylinderView(0.5, 1.0, Range(0, 50)),
      CylinderView(0.5, 1.0, Range(0, 50)),    // the same voxels again: worth nothing after the first
      CylinderView(1.0, 1.0, Range(50, 90)),
      CylinderView(2.0, 1.0, Range(85, 100)),  // 15 voxels: below the minimum
  };
  const CoverageSelection selection = SelectCoverageViews(candidates, 100, from, Options());
  EXPECT_EQ(selection.order, std::vector<int>({0, 2}));
  EXPECT_EQ(selection.new_gain, std::vector<int>({50, 40}));
  EXPECT_EQ(selection.best_gain, 50);
}

TEST(CoverageViewsTest, GainIsWeighedAgainstFlightTime) {
  const CoverageView from = CylinderView(0.0, 1.0, {});
  // 60 voxels half way round (15.7 s) against 40 voxels next door (0.5 s): 60 / 25.7 < 40 / 10.5.
  const std::vector<CoverageView> candidates = {CylinderView(kPi, 1.0, Range(0, 60)),
                                                CylinderView(0.1, 1.0, Range(60, 100))};
  const CoverageSelection selection = SelectCoverageViews(candidates, 100, from, Options());
  ASSERT_EQ(selection.order.size(), 2u);
  EXPECT_EQ(selection.order.front(), 1);
}

TEST(CoverageViewsTest, NothingIsPickedWhenNoViewSeesEnough) {
  const std::vector<CoverageView> candidates = {CylinderView(0.5, 1.0, Range(0, 29))};
  const CoverageSelection selection = SelectCoverageViews(candidates, 29, CylinderView(0.0, 1.0, {}), Options());
  EXPECT_TRUE(selection.order.empty());
  EXPECT_EQ(selection.best_gain, 29);
}

TEST(CoverageViewsTest, FlightTimeIsTheSlowestCoordinateOrTheWayOverTheRing) {
  const CoverageSelectionOptions options = [] {
    CoverageSelectionOptions o = Options();
    o.ring_radius_m = 2.0;
    o.ring_z_m = 6.0;
    return o;
  }();
  EXPECT_NEAR(CoverageFlightTime_s(CylinderView(0, 1, {}), CylinderView(kPi / 2, 1, {}), options), kPi / 2 / 0.2, 1e-9);
  EXPECT_NEAR(CoverageFlightTime_s(CylinderView(0, 1, {}), CylinderView(0, 4, {}), options), 3.0 / 0.2, 1e-9);
  CoverageView ring = CylinderView(kPi / 2, 6.0, {}, 2.0);
  ring.on_ring = true;
  // Climb 5 m to the ring's height (25 s), 2 m in (2.5 s), a quarter turn (7.85 s).
  EXPECT_NEAR(CoverageFlightTime_s(CylinderView(0, 1, {}), ring, options), 25.0 + 2.5 + kPi / 2 / 0.2, 1e-9);
}

// Samples a tour's paths back to back.
std::vector<geometry::PoseSetpoint> Sample(const CoverageTourFlight& flight, double step_s) {
  std::vector<geometry::PoseSetpoint> samples;
  for (const Trajectory::Path& path : flight.paths) {
    const double duration_s = std::visit([](const auto& p) { return p.duration_s(); }, path);
    for (double t = 0; t <= duration_s; t += step_s) {
      samples.push_back(std::visit([t](const auto& p) { return p.Evaluate(t); }, path));
    }
    samples.push_back(std::visit([duration_s](const auto& p) { return p.Evaluate(duration_s); }, path));
  }
  return samples;
}

TEST(CoverageViewsTest, TheTourReachesTheRingOnlyAboveTheTopAndEndsOnTheCylinder) {
  CoverageSelectionOptions options = Options();
  options.limits.blend_time_s = 2.0;
  options.ring_radius_m = 1.8;
  options.ring_z_m = 5.5;
  MotionLimits ring_limits = options.limits;
  ring_limits.horizontal_velocity_m_s = 0.36;
  CoverageView ring_a = CylinderView(1.0, 5.5, {}, 1.8);
  ring_a.on_ring = true;
  ring_a.view.pitch_rad = 0.436;
  CoverageView ring_b = ring_a;
  ring_b = CylinderView(2.0, 5.5, {}, 1.8);
  ring_b.on_ring = true;
  ring_b.view.pitch_rad = 0.436;
  const std::vector<CoverageView> tour = {CylinderView(0.5, 2.0, {}), ring_a, ring_b, CylinderView(3.0, 1.0, {})};
  geometry::PoseSetpoint from;
  from.position_m = Eigen::Vector3d(4, 0, 3.0);
  from.yaw_rad = kPi;
  const CoverageTourFlight flight = BuildCoverageTour(from, tour, options, ring_limits);
  ASSERT_EQ(flight.arrival_s.size(), 4u);
  EXPECT_TRUE(std::is_sorted(flight.arrival_s.begin(), flight.arrival_s.end()));
  const std::vector<geometry::PoseSetpoint> samples = Sample(flight, 0.05);
  ASSERT_FALSE(samples.empty());
  EXPECT_TRUE(samples.front().position_m.isApprox(from.position_m, 1e-9));
  for (size_t i = 1; i < samples.size(); ++i) {
    // Continuous (each path starts where the previous one ended) and never inside the polar
    // cylinder below the ring's height.
    EXPECT_LT((samples[i].position_m - samples[i - 1].position_m).norm(), 0.1) << i;
    const double radius_m = samples[i].position_m.head<2>().norm();
    if (radius_m < 4.0 - 1e-6) {
      EXPECT_GT(samples[i].position_m.z(), 5.5 - 1e-6) << i;
    }
    // Above the top the camera looks down (the climb pitches to the ring's pitch on the way).
    if (samples[i].position_m.z() > 5.0) {
      EXPECT_GT(samples[i].pitch_rad, 0.2) << i;
    }
  }
  EXPECT_NEAR(samples.back().position_m.head<2>().norm(), 4.0, 1e-6);
  // At each arrival the vehicle is at its view, up to the corner the blend cuts when flying
  // through without a dwell (polar_trajectory.h).
  double start_s = 0.0;
  size_t view = 0;
  for (const Trajectory::Path& path : flight.paths) {
    const double duration_s = std::visit([](const auto& p) { return p.duration_s(); }, path);
    while (view < tour.size() && flight.arrival_s[view] <= start_s + duration_s + 1e-9) {
      const double t = flight.arrival_s[view] - start_s;
      const geometry::PoseSetpoint at = std::visit([t](const auto& p) { return p.Evaluate(t); }, path);
      EXPECT_LT((at.position_m - tour[view].view.position_m).norm(), 0.15) << view;
      EXPECT_NEAR(at.pitch_rad, tour[view].view.pitch_rad, 0.05) << view;
      ++view;
    }
    start_s += duration_s;
  }
  EXPECT_EQ(view, tour.size());
}

// The analytic reference cylinder (radius 1 m, 4.5 m tall) as the first flight leaves it: the
// wall observed, the space around it free up to 0.5 m above the top, the top itself unknown.
occupancy::OccupancyGrid WallSeenTopUnseen() {
  occupancy::OccupancyGrid grid({-3.5, -3.5, 0.0}, {70, 70, 70}, 0.1);
  for (int k = 0; k < 50; ++k) {
    for (int j = 0; j < 70; ++j) {
      for (int i = 0; i < 70; ++i) {
        const Eigen::Vector3d c = grid.Centre_m({i, j, k});
        const double r = c.head<2>().norm();
        if (r >= 1.0 && r < 1.1 && c.z() < 4.5) grid.Set({i, j, k}, occupancy::VoxelState::kOccupied);
        if (r >= 1.1 || c.z() > 4.5) grid.Set({i, j, k}, occupancy::VoxelState::kFree);
      }
    }
  }
  return grid;
}

TEST(CoverageViewsTest, OnlyViewsFromAboveSeeTheUnobservedTop) {
  const occupancy::OccupancyGrid grid = WallSeenTopUnseen();
  const std::vector<occupancy::FrontierVoxel> frontier = occupancy::FindSurfaceFrontier(grid, {3.5, 0.25, 4.7});
  ASSERT_GT(frontier.size(), 50u);
  for (const auto& voxel : frontier) EXPECT_NEAR(voxel.centre_m.z(), 4.45, 1e-9);  // the top's layer
  PlannerCamera camera;
  camera.model = {640, 480, 381.36, 381.36, 319.5, 239.5, 0.11};
  CoverageCandidateOptions options;
  options.polar_radius_m = 4.0;
  options.min_z_m = 0.5;
  options.max_z_m = 5.0;
  options.pitches_rad = {0.0, 0.436};
  options.ring_radius_m = 1.85;
  options.ring_z_m = 5.5;
  const std::vector<CoverageView> views = EvaluateCandidateViews(grid, frontier, options, camera, {});
  ASSERT_EQ(views.size(), 10u * 18 * 2 + 18);
  size_t best = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    if (views[i].view.position_m.z() < 4.0) {
      EXPECT_TRUE(views[i].visible.empty()) << i;
    }
    if (views[i].visible.size() > views[best].visible.size()) best = i;
  }
  EXPECT_TRUE(views[best].on_ring);
  for (const CoverageView& view : views) {
    if (view.on_ring) {
      EXPECT_GT(view.visible.size(), 0u);
    }
  }
}

}  // namespace
}  // namespace uavrecon::planner

namespace uavrecon::planner {
namespace {

TEST(CoverageViewsTest, TheTourOrderIsNearestNeighbourImprovedBy2Opt) {
  const CoverageView from = CylinderView(0.0, 1.0, {});
  // Bearings 0.2, 0.4, ..., 1.6 rad at one height, given shuffled: the shortest open tour from
  // bearing 0 sweeps them in increasing bearing.
  std::vector<CoverageView> views;
  for (const int k : {5, 1, 7, 3, 2, 8, 4, 6}) views.push_back(CylinderView(0.2 * k, 1.0, {}));
  const std::vector<int> order = OrderCoverageViews(views, from, Options());
  ASSERT_EQ(order.size(), views.size());
  for (size_t k = 1; k < order.size(); ++k) {
    EXPECT_LT(std::atan2(views[order[k - 1]].view.position_m.y(), views[order[k - 1]].view.position_m.x()),
              std::atan2(views[order[k]].view.position_m.y(), views[order[k]].view.position_m.x()));
  }
  EXPECT_NEAR(CoverageTourTime_s(views, order, from, Options()), 1.6 / 0.2, 1e-9);
  // A case nearest neighbour gets wrong: from bearing 0 it flies 0.3, -0.4, -0.8 and then all the
  // way to 1.0 (3.2 rad); reversing the first three gives -0.8, -0.4, 0.3, 1.0 (2.6 rad).
  const std::vector<CoverageView> mixed = {CylinderView(0.3, 1.0, {}), CylinderView(-0.4, 1.0, {}),
                                           CylinderView(-0.8, 1.0, {}), CylinderView(1.0, 1.0, {})};
  const std::vector<int> nearest_first = {0, 1, 2, 3};  // 0.3, -0.4, -0.8, 1.0: what NN flies
  const std::vector<int> improved = OrderCoverageViews(mixed, from, Options());
  EXPECT_NEAR(CoverageTourTime_s(mixed, nearest_first, from, Options()), 3.2 / 0.2, 1e-9);
  EXPECT_NEAR(CoverageTourTime_s(mixed, improved, from, Options()), 2.6 / 0.2, 1e-9);
  EXPECT_TRUE(OrderCoverageViews({}, from, Options()).empty());
}

}  // namespace
}  // namespace uavrecon::planner
