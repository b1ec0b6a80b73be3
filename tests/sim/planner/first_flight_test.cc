#include "sim/planner/first_flight.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "sim/geometry/angles.h"
#include "sim/planner/coverage_planner.h"
#include "sim/spec/defaults.h"

namespace uavrecon::planner {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfFov_rad = 0.5621;  // the default camera's vertical half field of view

// Points on the cylinder r = 1 from z = 0.1 to `height_m`, ~1300 per metre of height, in a
// fixed random order, with a hole (bearing 1 rad, z 0.8-1.2 m) for the NBVs to fill.
std::vector<MapPoint> ObjectCloud(double height_m) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> height(0.1, height_m);
  std::vector<MapPoint> cloud;
  const int count = static_cast<int>(1300 * height_m);
  for (int i = 0; i < count; ++i) {
    const double a = angle(rng);
    const double z = height(rng);
    if (std::abs(a - 1.0) < 0.3 && std::abs(z - 1.0) < 0.2) continue;
    cloud.push_back({Eigen::Vector3f(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)),
                                     static_cast<float>(z)),
                     2});
  }
  return cloud;
}

// What SLAM would have mapped of `cloud` once the camera has been as high as `highest_z_m`
// at a 3 m standoff: everything up to the view's upper edge less ORB's border (the top
// 4.7 deg of the view), as seen with pitch 0.
std::vector<MapPoint> SeenUpTo(const std::vector<MapPoint>& cloud, double highest_z_m) {
  const double limit_z_m = highest_z_m + 3.0 * std::tan(kHalfFov_rad - geometry::DegToRad(4.7));
  std::vector<MapPoint> seen;
  for (const MapPoint& p : cloud) {
    if (p.position_m.z() <= limit_z_m) seen.push_back(p);
  }
  return seen;
}

struct FirstFlight {
  std::optional<TopLoop> loop;
  double highest_z_m = 0.0;         // of the setpoints during the first flight
  double max_velocity_jump_m_s = 0.0;
  double end_z_m = 0.0;             // where HELIX_UP ended
  double end_pitch_rad = 0.0;
  double turned_after_loop_rad = 0.0;  // bearing covered at the loop's height
  std::vector<uavrecon::v1::NbvPlan> plans;
};

// Flies the planner from the start to the end of HELIX_UP (or `max_time_s`), then on for
// `extra_s` to collect the first NBV plans, with the vehicle on its setpoint and the map of
// what it has seen.
FirstFlight Fly(const uavrecon::v1::PlannerSpec& spec, double object_height_m, double extra_s = 0.0) {
  const std::vector<MapPoint> cloud = ObjectCloud(object_height_m);
  PlannerCamera camera;
  camera.vertical_half_fov_rad = kHalfFov_rad;
  auto planner = CoveragePlanner::Create(spec, Eigen::Vector3d(4, 0, 0), kPi, 0.0, camera).value();
  FirstFlight flight;
  geometry::PoseSetpoint previous = planner->SetpointAt(0.0);
  double highest_seen_z_m = 0.0;
  bool climbed = false;
  double helix_end_s = -1.0;
  bool was_on_loop = false;
  double last_theta = 0.0;
  for (double t = 0.0; t < 400.0; t += 1.0) {
    for (int k = 1; k <= 500; ++k) {
      const geometry::PoseSetpoint s = planner->SetpointAt(t + 0.002 * k);
      flight.max_velocity_jump_m_s =
          std::max(flight.max_velocity_jump_m_s, (s.velocity_m_s - previous.velocity_m_s).norm());
      previous = s;
      highest_seen_z_m = std::max(highest_seen_z_m, s.position_m.z());
      if (helix_end_s < 0) flight.highest_z_m = std::max(flight.highest_z_m, s.position_m.z());
      // The bearing turned while at the loop's height (between consecutive samples there).
      const double theta = std::atan2(s.position_m.y(), s.position_m.x());
      const bool on_loop = planner->top_loop() && helix_end_s < 0 &&
                           std::abs(s.position_m.z() - planner->top_loop()->z_m) < 1e-6;
      if (on_loop && was_on_loop) flight.turned_after_loop_rad += std::abs(geometry::WrapToPi(theta - last_theta));
      was_on_loop = on_loop;
      last_theta = theta;
    }
    const double now_s = t + 1.0;
    const geometry::PoseSetpoint here = planner->SetpointAt(now_s);
    planner->Update({now_s, SeenUpTo(cloud, highest_seen_z_m), here.position_m});
    if (auto plan = planner->TakeNewPlan()) flight.plans.push_back(*plan);
    if (planner->phase() == uavrecon::v1::HELIX_UP) climbed = true;
    if (climbed && helix_end_s < 0 && planner->phase() != uavrecon::v1::HELIX_UP) {
      helix_end_s = now_s;
      flight.end_z_m = here.position_m.z();
      flight.end_pitch_rad = here.pitch_rad;
      flight.loop = planner->top_loop();
    }
    if (helix_end_s >= 0 && now_s >= helix_end_s + extra_s) break;
  }
  return flight;
}

uavrecon::v1::PlannerSpec Spec(uavrecon::v1::PlannerStrategy strategy, uavrecon::v1::FirstFlight first) {
  uavrecon::v1::PlannerSpec spec = spec::DefaultMissionSpec().planner();
  spec.set_strategy(strategy);
  spec.set_first_flight(first);
  return spec;
}

TEST(SizeFreeClimbTest, StopsOnlyWhenTheTopIsInViewAndNoLongerRising) {
  SizeFreeClimbOptions options;
  SizeFreeClimb climb(options);
  ObservedTop top{500, 2.0, 1.0};
  // Camera at 0.5 m, 3 m from the top's rim: the top 1.5 m above it is 26.6 deg up, beyond
  // half the half field of view (16.1 deg).
  EXPECT_FALSE(climb.Observe(0.0, top, 0.5, 0.0).has_value());
  EXPECT_FALSE(climb.Observe(1.0, top, 0.9, 0.0).has_value());
  // In view (0.7 m above the camera: 13.1 deg) but only watched for 1 s: not yet settled.
  EXPECT_FALSE(climb.Observe(1.5, top, 1.3, 0.0).has_value());
  const std::optional<TopLoop> loop = climb.Observe(2.0, top, 1.4, 0.0);
  ASSERT_TRUE(loop.has_value());
  EXPECT_DOUBLE_EQ(loop->z_m, 2.5);
  EXPECT_DOUBLE_EQ(loop->standoff_m, 3.0);
  // The rim a third of the half field of view above the axis.
  EXPECT_NEAR(loop->pitch_rad, std::atan2(0.5, 3.0) + kHalfFov_rad / 3.0, 1e-12);
}

TEST(SizeFreeClimbTest, ATopThatRisesWithTheCameraIsNotTheTop) {
  SizeFreeClimb climb{SizeFreeClimbOptions{}};
  // The object goes on above the view: its observed top climbs 0.14 m/s with the camera.
  for (int t = 0; t <= 20; ++t) {
    const double camera_z_m = 0.5 + 0.143 * t;
    EXPECT_FALSE(climb.Observe(t, {500, camera_z_m + 0.7, 1.0}, camera_z_m, 0.0).has_value()) << t;
  }
}

TEST(SizeFreeClimbTest, TooFewPointsAreNotJudged) {
  SizeFreeClimb climb{SizeFreeClimbOptions{}};
  for (int t = 0; t <= 10; ++t) EXPECT_FALSE(climb.Observe(t, {10, 1.0, 1.0}, 2.0, 0.0).has_value());
}

TEST(MeasureObservedTopTest, IgnoresUnsupportedOutliersAndTheGround) {
  std::vector<Eigen::Vector3f> cloud;
  for (const MapPoint& p : ObjectCloud(2.0)) cloud.push_back(p.position_m);
  cloud.push_back(Eigen::Vector3f(3.0f, 0.0f, 4.5f));  // a mismatched stereo point above
  const ObservedTop top = MeasureObservedTop(cloud, 0.4, 30, 0.25);
  EXPECT_NEAR(top.top_z_m, 2.0, 0.01);
  EXPECT_NEAR(top.top_radius_m, 1.0, 0.01);
}

TEST(CoveragePlannerFirstFlightTest, SizeFreeStopsAMarginAboveAShortObjectPitchedDown) {
  for (const auto strategy : {uavrecon::v1::DENSITY_NBV, uavrecon::v1::DENSITY_NBV_PLUS}) {
    const FirstFlight flight = Fly(Spec(strategy, uavrecon::v1::SIZE_FREE), 1.5);
    ASSERT_TRUE(flight.loop.has_value()) << uavrecon::v1::PlannerStrategy_Name(strategy);
    EXPECT_NEAR(flight.loop->top_z_m, 1.5, 0.02);
    EXPECT_NEAR(flight.loop->z_m, 2.0, 0.02);
    EXPECT_GT(flight.loop->pitch_rad, geometry::DegToRad(15.0));
    // Never above the loop, and the first flight ends there, pitched down, after a whole turn.
    EXPECT_LT(flight.highest_z_m, flight.loop->z_m + 1e-6);
    EXPECT_NEAR(flight.end_z_m, flight.loop->z_m, 1e-6);
    EXPECT_NEAR(flight.end_pitch_rad, flight.loop->pitch_rad, 1e-6);
    // A whole turn between the loop's two knots; the blend into the loop's height takes the
    // first ~0.1 rad of it (the turn goes on meanwhile, still rising).
    EXPECT_GT(flight.turned_after_loop_rad, 2.0 * kPi - 0.25);
    EXPECT_LT(flight.max_velocity_jump_m_s, 5e-3);
  }
}

TEST(CoveragePlannerFirstFlightTest, SizeFreeNbvsDoNotLookPastTheObservedTop) {
  uavrecon::v1::PlannerSpec spec = Spec(uavrecon::v1::DENSITY_NBV, uavrecon::v1::SIZE_FREE);
  const FirstFlight flight = Fly(spec, 1.5, 60.0);
  ASSERT_FALSE(flight.plans.empty());
  const double pitch_rad = geometry::DegToRad(spec.nbv_pitch_deg());
  for (const auto& plan : flight.plans) {
    for (const auto& view : plan.views()) {
      // The optical axis meets the object's rim (3 m in) at or below the observed top.
      EXPECT_LE(view.position_m().z() - 3.0 * std::tan(pitch_rad), 1.5 + 0.02) << plan.round();
    }
  }
}

TEST(CoveragePlannerFirstFlightTest, SizeFreeOnATallObjectClimbsToTheHelixHeightBound) {
  const FirstFlight flight = Fly(Spec(uavrecon::v1::DENSITY_NBV, uavrecon::v1::SIZE_FREE), 7.0);
  EXPECT_FALSE(flight.loop.has_value());
  EXPECT_NEAR(flight.end_z_m, 5.0, 1e-6);  // initial 0.5 m + helix_height_m 4.5 m
  EXPECT_NEAR(flight.highest_z_m, 5.0, 1e-6);
}

TEST(CoveragePlannerFirstFlightTest, ThesisHelixAndTheHelixBaselinesIgnoreTheObject) {
  for (const auto& [strategy, first] :
       {std::pair{uavrecon::v1::DENSITY_NBV, uavrecon::v1::THESIS_HELIX},
        std::pair{uavrecon::v1::HELIX, uavrecon::v1::SIZE_FREE},
        std::pair{uavrecon::v1::DENSITY_NBV, uavrecon::v1::FIRST_FLIGHT_UNSPECIFIED}}) {
    uavrecon::v1::PlannerSpec spec = Spec(strategy, first);
    spec.set_baseline_helix_rotations(1.0);
    const FirstFlight flight = Fly(spec, 1.5);
    EXPECT_FALSE(flight.loop.has_value()) << uavrecon::v1::PlannerStrategy_Name(strategy);
    EXPECT_NEAR(flight.end_z_m, 5.0, 1e-6) << uavrecon::v1::PlannerStrategy_Name(strategy);
  }
}

}  // namespace
}  // namespace uavrecon::planner
