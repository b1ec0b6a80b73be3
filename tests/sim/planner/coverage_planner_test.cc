#include "sim/planner/coverage_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"
#include "sim/spec/defaults.h"

namespace uavrecon::planner {
namespace {

using uavrecon::v1::FlightPhase;

constexpr double kPi = std::numbers::pi;

// Points on the cylinder r = 1, z in [0.1, 4.5) with a hole, in a fixed random order.
std::vector<MapPoint> CylinderCloud(int count) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> height(0.1, 4.5);
  std::vector<MapPoint> map;
  while (static_cast<int>(map.size()) < count) {
    const double a = angle(rng);
    const double z = height(rng);
    if (std::abs(a - 1.0) < 0.4 && std::abs(z - 2.5) < 0.5) continue;
    map.push_back({Eigen::Vector3f(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)),
                                   static_cast<float>(z)),
                   2});
  }
  return map;
}

// The thesis's Algorithm 1 with its initial helix (the size-free first flight has its own
// tests, first_flight_test.cc).
uavrecon::v1::PlannerSpec Spec(uavrecon::v1::PlannerStrategy strategy) {
  uavrecon::v1::PlannerSpec spec = spec::DefaultMissionSpec().planner();
  spec.set_strategy(strategy);
  spec.set_first_flight(uavrecon::v1::THESIS_HELIX);
  return spec;
}

struct FlightLog {
  std::vector<FlightPhase> phases;    // consecutive duplicates removed
  std::vector<double> phase_start_s;  // the update time each entry of `phases` began
  std::vector<uavrecon::v1::NbvPlan> plans;
  uavrecon::v1::TerminationReason reason = uavrecon::v1::TERMINATION_REASON_UNSPECIFIED;
  double end_s = 0.0;
  double max_cylinder_radius_error_m = 0.0;  // outside TAKEOFF and RETURN
  double max_yaw_error_rad = 0.0;            // on the cylinder
  double max_velocity_jump_m_s = 0.0;        // between 500 Hz samples
  double min_radius_m = 1e9;                 // closest approach to the axis
  geometry::PoseSetpoint final_setpoint;
  double final_radius_m = 0.0;
  std::map<VoxelKey, int> visits;
};

// Drives the planner with `map_at(t)` and the vehicle exactly on the setpoint, updating every
// update_period_s and sampling setpoints at 500 Hz in between.
template <typename MapAt>
FlightLog Drive(const uavrecon::v1::PlannerSpec& spec, const MapAt& map_at, double max_time_s) {
  const Eigen::Vector3d start(4.0, 0.0, 0.0);
  auto planner = CoveragePlanner::Create(spec, start, kPi).value();
  FlightLog run;
  run.phases.push_back(planner->phase());
  run.phase_start_s.push_back(0.0);
  const double period_s = spec.update_period_s();
  bool on_adapted_cylinder =
      spec.strategy() != uavrecon::v1::DENSITY_NBV_PLUS || !spec.nbv_plus().adapt_geometry();
  geometry::PoseSetpoint previous = planner->SetpointAt(0.0);
  double t = 0.0;
  for (; t < max_time_s && !planner->done(); t += period_s) {
    const FlightPhase phase = planner->phase();
    const double radius_m = planner->polar_radius_m();
    for (int k = 1; k <= static_cast<int>(std::round(period_s / 0.002)); ++k) {
      const geometry::PoseSetpoint s = planner->SetpointAt(t + 0.002 * k);
      run.max_velocity_jump_m_s =
          std::max(run.max_velocity_jump_m_s, (s.velocity_m_s - previous.velocity_m_s).norm());
      run.min_radius_m = std::min(run.min_radius_m, s.position_m.head<2>().norm());
      previous = s;
      // NBV+ (d) makes one radial move onto the adapted cylinder at the start of inspection.
      // Samples are checked from the first one on the adapted cylinder.
      if (phase == uavrecon::v1::INSPECTION && !on_adapted_cylinder &&
          std::abs(s.position_m.head<2>().norm() - radius_m) < 1e-9) {
        on_adapted_cylinder = true;
      }
      if (phase == uavrecon::v1::HELIX_UP || phase == uavrecon::v1::HELIX_DOWN ||
          (phase == uavrecon::v1::INSPECTION && on_adapted_cylinder)) {
        run.max_cylinder_radius_error_m = std::max(
            run.max_cylinder_radius_error_m, std::abs(s.position_m.head<2>().norm() - radius_m));
        run.max_yaw_error_rad = std::max(
            run.max_yaw_error_rad,
            std::abs(geometry::WrapToPi(s.yaw_rad - geometry::YawFacingAxis(s.position_m))));
      }
    }
    const std::vector<MapPoint> map = map_at(t + period_s);
    planner->Update({t + period_s, map, planner->SetpointAt(t + period_s).position_m});
    if (planner->phase() != run.phases.back()) {
      run.phases.push_back(planner->phase());
      run.phase_start_s.push_back(t + period_s);
    }
    if (auto plan = planner->TakeNewPlan()) run.plans.push_back(*plan);
  }
  run.reason = planner->termination_reason();
  run.end_s = t;
  run.final_setpoint = planner->SetpointAt(t);
  run.final_radius_m = planner->polar_radius_m();
  run.visits = planner->voxel_visits();
  return run;
}

const auto kEmptyMap = [](double) { return std::vector<MapPoint>(); };

TEST(CoveragePlannerTest, RejectsInvalidSpecs) {
  uavrecon::v1::PlannerSpec spec = Spec(uavrecon::v1::HELIX);
  spec.set_polar_radius_m(-1.0);
  spec.set_voxel_resolution_m(0.0);
  const auto planner = CoveragePlanner::Create(spec, Eigen::Vector3d(4, 0, 0), kPi);
  ASSERT_FALSE(planner.ok());
  EXPECT_EQ(planner.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(planner.status().message().find("planner.polar_radius_m"), std::string::npos);
  EXPECT_NE(planner.status().message().find("planner.voxel_resolution_m"), std::string::npos);
  EXPECT_FALSE(CoveragePlanner::Create(Spec(uavrecon::v1::PLANNER_STRATEGY_UNSPECIFIED),
                                       Eigen::Vector3d(4, 0, 0), kPi)
                   .ok());
  EXPECT_TRUE(
      CoveragePlanner::Create(Spec(uavrecon::v1::DENSITY_NBV_PLUS), Eigen::Vector3d(4, 0, 0), kPi)
          .ok());
}

TEST(CoveragePlannerTest, HelixFliesOneUpwardHelixThenStops) {
  uavrecon::v1::PlannerSpec spec = Spec(uavrecon::v1::HELIX);
  spec.set_baseline_helix_rotations(2.0);
  const FlightLog run = Drive(spec, kEmptyMap, 2000.0);
  EXPECT_EQ(run.phases, (std::vector<FlightPhase>{uavrecon::v1::TAKEOFF, uavrecon::v1::WAIT,
                                                  uavrecon::v1::HELIX_UP, uavrecon::v1::WAIT,
                                                  uavrecon::v1::DONE}));
  EXPECT_EQ(run.reason, uavrecon::v1::PLANNER_DONE);
  // Lifted to 0.5 m, then 4.5 m of helix; two whole turns end at the start bearing.
  EXPECT_NEAR(run.final_setpoint.position_m.z(), 5.0, 1e-9);
  EXPECT_NEAR(run.final_setpoint.position_m.x(), 4.0, 1e-9);
  EXPECT_NEAR(run.final_setpoint.position_m.y(), 0.0, 1e-9);
  EXPECT_LT(run.max_cylinder_radius_error_m, 1e-3);
  EXPECT_LT(run.max_yaw_error_rad, 1e-9);
  EXPECT_LT(run.max_velocity_jump_m_s, 2e-3);
  EXPECT_TRUE(run.plans.empty());
}

TEST(CoveragePlannerTest, DoubleHelixFliesUpThenDown) {
  uavrecon::v1::PlannerSpec spec = Spec(uavrecon::v1::DOUBLE_HELIX);
  spec.set_double_helix_rotations_per_leg(1.5);
  const FlightLog run = Drive(spec, kEmptyMap, 2000.0);
  EXPECT_EQ(run.phases, (std::vector<FlightPhase>{uavrecon::v1::TAKEOFF, uavrecon::v1::WAIT,
                                                  uavrecon::v1::HELIX_UP, uavrecon::v1::WAIT,
                                                  uavrecon::v1::HELIX_DOWN, uavrecon::v1::WAIT,
                                                  uavrecon::v1::DONE}));
  EXPECT_EQ(run.reason, uavrecon::v1::PLANNER_DONE);
  // Three half turns in all end at the opposite bearing, back at the initial height.
  EXPECT_NEAR(run.final_setpoint.position_m.z(), 0.5, 1e-9);
  EXPECT_NEAR(run.final_setpoint.position_m.x(), 4.0, 1e-9);
  EXPECT_NEAR(run.final_setpoint.position_m.y(), 0.0, 1e-6);
  EXPECT_LT(run.max_cylinder_radius_error_m, 1e-3);
}

TEST(CoveragePlannerTest, DensityNbvFollowsAlgorithmOneAndStopsWhenPointsSaturate) {
  const std::vector<MapPoint> cloud = CylinderCloud(6000);
  // The map fills during the helix and saturates at t = 40 s.
  const auto map_at = [&](double t) {
    const size_t n = std::min<size_t>(cloud.size(), static_cast<size_t>(150.0 * t));
    return std::vector<MapPoint>(cloud.begin(), cloud.begin() + n);
  };
  const uavrecon::v1::PlannerSpec spec = Spec(uavrecon::v1::DENSITY_NBV);
  const FlightLog run = Drive(spec, map_at, 3000.0);
  ASSERT_GE(run.phases.size(), 8u);
  const std::vector<FlightPhase> head(run.phases.begin(), run.phases.begin() + 6);
  EXPECT_EQ(head, (std::vector<FlightPhase>{uavrecon::v1::TAKEOFF, uavrecon::v1::WAIT,
                                            uavrecon::v1::HELIX_UP, uavrecon::v1::WAIT,
                                            uavrecon::v1::INSPECTION, uavrecon::v1::WAIT}));
  for (size_t i = 4; i + 2 < run.phases.size(); ++i) {
    EXPECT_EQ(run.phases[i], (i % 2 == 0) ? uavrecon::v1::INSPECTION : uavrecon::v1::WAIT);
  }
  EXPECT_EQ(run.phases[run.phases.size() - 2], uavrecon::v1::RETURN);
  EXPECT_EQ(run.phases.back(), uavrecon::v1::DONE);
  EXPECT_EQ(run.reason, uavrecon::v1::POINTS_SATURATED);
  // Saturated from t = 40 s: the first check at least 60 s later ends the mission.
  ASSERT_FALSE(run.plans.empty());
  EXPECT_EQ(run.plans.front().round(), 1);
  for (const auto& plan : run.plans) {
    for (const auto& view : plan.views()) {
      EXPECT_NEAR(std::hypot(view.position_m().x(), view.position_m().y()), 4.0, 1e-9);
      EXPECT_DOUBLE_EQ(view.pitch_deg(), 10.0);
    }
  }
  EXPECT_LT(run.max_cylinder_radius_error_m, 1e-3);
  EXPECT_LT(run.max_yaw_error_rad, 1e-9);
  EXPECT_LT(run.max_velocity_jump_m_s, 2.5e-3);
  // Back at the start, at rest.
  EXPECT_NEAR((run.final_setpoint.position_m - Eigen::Vector3d(4, 0, 0)).norm(), 0.0, 1e-9);
  EXPECT_EQ(run.final_setpoint.velocity_m_s.norm(), 0.0);
}

TEST(CoveragePlannerTest, DensityNbvRevisitsWeakVoxelsUntilTheTimeLimit) {
  // A map that never changes (weak texture) with saturation disabled: the thesis's method
  // plans the same voxels every round (6.2 item 1) until max_mission_time_s.
  const std::vector<MapPoint> cloud = CylinderCloud(6000);
  uavrecon::v1::PlannerSpec spec = Spec(uavrecon::v1::DENSITY_NBV);
  spec.mutable_termination()->set_points_growth_threshold(0);
  spec.mutable_termination()->set_max_mission_time_s(600.0);
  spec.set_dwell_time_s(0.5);
  const FlightLog run = Drive(
      spec, [&](double) { return cloud; }, 3000.0);
  EXPECT_EQ(run.reason, uavrecon::v1::MAX_SIM_TIME);
  ASSERT_GE(run.plans.size(), 3u);
  EXPECT_EQ(run.plans[0].views_size(), run.plans[2].views_size());
  for (const auto& [key, count] : run.visits) EXPECT_GE(count, 3);
}

TEST(CoveragePlannerTest, TimeLimitStopsATourInFlightSmoothly) {
  const std::vector<MapPoint> cloud = CylinderCloud(6000);
  uavrecon::v1::PlannerSpec spec = Spec(uavrecon::v1::DENSITY_NBV);
  spec.mutable_termination()->set_max_mission_time_s(50.0);  // inside the first tour
  const FlightLog run = Drive(
      spec, [&](double) { return cloud; }, 3000.0);
  EXPECT_EQ(run.reason, uavrecon::v1::MAX_SIM_TIME);
  ASSERT_EQ(run.plans.size(), 1u);
  ASSERT_GE(run.phases.size(), 3u);
  EXPECT_EQ(run.phases[run.phases.size() - 3], uavrecon::v1::WAIT);
  EXPECT_EQ(run.phases[run.phases.size() - 2], uavrecon::v1::RETURN);
  // Stopped at 50 s within one blend window (2.4 s), WAIT at the next update, RETURN after.
  EXPECT_LE(run.phase_start_s[run.phases.size() - 2], 50.0 + 2.4 + 2.0 + 1e-9);
  EXPECT_LT(run.max_velocity_jump_m_s, 2.5e-3);
  EXPECT_LT(run.max_cylinder_radius_error_m, 1e-3);
  EXPECT_NEAR((run.final_setpoint.position_m - Eigen::Vector3d(4, 0, 0)).norm(), 0.0, 1e-9);
}

TEST(CoveragePlannerTest, NbvPlusStopsRecurringVoxelsThenStopsWhenNoNbvsAreLeft) {
  const std::vector<MapPoint> cloud = CylinderCloud(6000);
  uavrecon::v1::PlannerSpec spec = Spec(uavrecon::v1::DENSITY_NBV_PLUS);
  spec.mutable_termination()->set_points_growth_threshold(0);  // saturation never fires
  spec.mutable_nbv_plus()->set_max_visits_per_voxel(2);
  spec.set_polar_radius_m(5.0);  // NBV+ (d) shrinks it to the cloud's 1 m + 3 m standoff
  const FlightLog run = Drive(
      spec, [&](double) { return cloud; }, 3000.0);
  EXPECT_EQ(run.reason, uavrecon::v1::NO_NBVS_LEFT);
  EXPECT_EQ(run.phases, (std::vector<FlightPhase>{uavrecon::v1::TAKEOFF, uavrecon::v1::WAIT,
                                                  uavrecon::v1::HELIX_UP, uavrecon::v1::WAIT,
                                                  uavrecon::v1::INSPECTION, uavrecon::v1::WAIT,
                                                  uavrecon::v1::INSPECTION, uavrecon::v1::WAIT,
                                                  uavrecon::v1::RETURN, uavrecon::v1::DONE}));
  ASSERT_EQ(run.plans.size(), 2u);
  std::set<std::pair<double, double>> first;
  std::set<std::pair<double, double>> second;
  for (const auto& v : run.plans[0].views())
    first.insert({v.voxel_centroid_m().x(), v.voxel_centroid_m().z()});
  for (const auto& v : run.plans[1].views())
    second.insert({v.voxel_centroid_m().x(), v.voxel_centroid_m().z()});
  EXPECT_EQ(first, second);
  for (const auto& [key, count] : run.visits) EXPECT_EQ(count, 2);
  EXPECT_NEAR(run.final_radius_m, 4.0, 1e-3);
  EXPECT_LT(run.max_cylinder_radius_error_m, 1e-3);
  EXPECT_LT(run.max_yaw_error_rad, 1e-9);
  EXPECT_GE(run.min_radius_m, 1.0 + 3.0 - 1e-3);  // never closer than cloud + standoff
  for (const auto& plan : run.plans) {
    for (const auto& view : plan.views()) {
      EXPECT_NEAR(std::hypot(view.position_m().x(), view.position_m().y()), run.final_radius_m,
                  1e-9);
    }
  }
  EXPECT_EQ(run.phases.back(), uavrecon::v1::DONE);
  EXPECT_LT(run.max_velocity_jump_m_s, 2.5e-3);
  EXPECT_NEAR((run.final_setpoint.position_m - Eigen::Vector3d(4, 0, 0)).norm(), 0.0, 1e-9);
}

TEST(CoveragePlannerTest, NbvPlusAdaptedRadiusIgnoresOutliersAndGroundNoise) {
  // The wall plus what real helices leave: an outlier cluster 3.3 m from the axis at the top
  // (stereo mismatches on the horizon) and ground noise 10 cm up, out to 3 m.
  std::vector<MapPoint> cloud = CylinderCloud(6000);
  for (int i = 0; i < 5; ++i) {
    cloud.push_back({Eigen::Vector3f(3.3f + 0.03f * i, -0.3f, 4.69f), 2});
  }
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double r = 1.2 + 1.8 * unit(rng), a = 2 * kPi * unit(rng);
    cloud.push_back({Eigen::Vector3f(static_cast<float>(r * std::cos(a)),
                                     static_cast<float>(r * std::sin(a)), 0.1f),
                     2});
  }
  uavrecon::v1::PlannerSpec spec = Spec(uavrecon::v1::DENSITY_NBV_PLUS);
  spec.set_polar_radius_m(5.0);
  const FlightLog plus = Drive(spec, [&](double) { return cloud; }, 60.0);
  EXPECT_NEAR(plus.final_radius_m, 1.0 + 3.0, 0.01);  // the wall's radius plus the standoff
  for (const auto& plan : plus.plans) {
    for (const auto& view : plan.views()) {
      const bool at_the_cluster =
          std::hypot(view.voxel_centroid_m().x(), view.voxel_centroid_m().y()) > 2.0 &&
          view.voxel_centroid_m().z() > 4.0;
      EXPECT_FALSE(at_the_cluster) << view.ShortDebugString();
    }
  }
  // Without the rule the outliers set the radius (3.4 m + 3 m).
  spec.mutable_nbv_plus()->set_min_support_points(0);
  const FlightLog thesis_extent = Drive(spec, [&](double) { return cloud; }, 60.0);
  EXPECT_GT(thesis_extent.final_radius_m, 6.0);
}

TEST(CoveragePlannerTest, NbvPlusTourIsShorterThanTheThesisOrder) {
  const std::vector<MapPoint> cloud = CylinderCloud(6000);
  uavrecon::v1::PlannerSpec thesis = Spec(uavrecon::v1::DENSITY_NBV);
  uavrecon::v1::PlannerSpec plus = Spec(uavrecon::v1::DENSITY_NBV_PLUS);
  plus.mutable_nbv_plus()->set_adapt_geometry(false);
  const auto map = [&](double) { return cloud; };
  const FlightLog a = Drive(thesis, map, 50.0);
  const FlightLog b = Drive(plus, map, 50.0);
  ASSERT_EQ(a.plans.size(), 1u);
  ASSERT_EQ(b.plans.size(), 1u);
  ASSERT_EQ(a.plans[0].views_size(), b.plans[0].views_size());
  const auto length = [](const uavrecon::v1::NbvPlan& plan) {
    double length_m = 0.0;
    double theta = 0.0;
    double z = 5.0;  // the helix ends at (4, 0, 5)
    for (const auto& v : plan.views()) {
      const double next = std::atan2(v.position_m().y(), v.position_m().x());
      length_m += std::hypot(4.0 * geometry::WrapToPi(next - theta), v.position_m().z() - z);
      theta = next;
      z = v.position_m().z();
    }
    return length_m;
  };
  EXPECT_LT(length(b.plans[0]), 0.7 * length(a.plans[0]));
}

TEST(CoveragePlannerTest, SameInputsGiveTheSamePlans) {
  const std::vector<MapPoint> cloud = CylinderCloud(4000);
  const uavrecon::v1::PlannerSpec spec = Spec(uavrecon::v1::DENSITY_NBV_PLUS);
  const FlightLog a = Drive(
      spec, [&](double) { return cloud; }, 400.0);
  const FlightLog b = Drive(
      spec, [&](double) { return cloud; }, 400.0);
  ASSERT_EQ(a.plans.size(), b.plans.size());
  for (size_t i = 0; i < a.plans.size(); ++i) {
    EXPECT_EQ(a.plans[i].SerializeAsString(), b.plans[i].SerializeAsString());
  }
  EXPECT_EQ(a.phases, b.phases);
}

TEST(NbvPlusTopViewTest, TopSurfaceHolesBecomeViewsFromAbove) {
  // A cylinder wall plus a sparse top disk at z = 4.5: its voxels are low-density with upward
  // normals near the cloud's top.
  std::vector<MapPoint> map = CylinderCloud(6000);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 60; ++i) {
    const double r = 0.95 * std::sqrt(unit(rng));
    const double a = 2 * kPi * unit(rng);
    map.push_back({Eigen::Vector3f(static_cast<float>(r * std::cos(a)),
                                   static_cast<float>(r * std::sin(a)), 4.5f),
                   2});
  }
  NbvPipelineOptions options;
  options.crop = {3.5, 0.05, 20.0};
  options.nop_threshold = 5;
  options.placement.polar_radius_m = 4.0;
  options.placement.max_z_m = 100.0;
  options.cover_top = true;
  options.top_pitch_rad = geometry::DegToRad(35.0);
  const NbvPipelineResult result = PlanNextBestViews(map, options, {});
  int top_views = 0;
  for (const NbvCandidate& nbv : result.nbvs) {
    if (!nbv.top_view) continue;
    ++top_views;
    EXPECT_GT(nbv.voxel_centroid_m.z(), 4.0);
    EXPECT_DOUBLE_EQ(nbv.view.pitch_rad, geometry::DegToRad(35.0));
    EXPECT_NEAR(nbv.view.position_m.head<2>().norm(), 4.0, 1e-9);
    EXPECT_GT(nbv.view.position_m.z(), 4.5 + 1.0);
  }
  EXPECT_GT(top_views, 0);
  options.cover_top = false;
  for (const NbvCandidate& nbv : PlanNextBestViews(map, options, {}).nbvs) {
    EXPECT_FALSE(nbv.top_view);
  }
}

}  // namespace
}  // namespace uavrecon::planner
