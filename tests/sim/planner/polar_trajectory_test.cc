#include "sim/planner/polar_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"

namespace uavrecon::planner {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kStep_s = 0.002;  // 500 Hz, the physics rate

MotionLimits TestLimits() {
  MotionLimits limits;
  limits.angular_velocity_rad_s = 0.2;
  limits.vertical_velocity_m_s = 0.2;
  limits.horizontal_velocity_m_s = 0.8;
  limits.yaw_rate_rad_s = 0.2;
  limits.pitch_rate_rad_s = 0.2;
  limits.blend_time_s = 2.4;
  return limits;
}

// Samples `evaluate` at 500 Hz over [0, duration] and checks the invariants every controller
// needs: central finite differences of position match velocity, of velocity match
// acceleration, and no jumps between consecutive samples.
template <typename Evaluate>
void ExpectSmooth(const Evaluate& evaluate, double duration_s) {
  double max_velocity_jump = 0.0;
  double max_velocity_error = 0.0;
  double max_acceleration_error = 0.0;
  geometry::PoseSetpoint previous = evaluate(-kStep_s);
  for (double t = 0.0; t <= duration_s + 1.0; t += kStep_s) {
    const geometry::PoseSetpoint now = evaluate(t);
    const geometry::PoseSetpoint before = evaluate(t - 1e-4);
    const geometry::PoseSetpoint after = evaluate(t + 1e-4);
    const Eigen::Vector3d fd_velocity = (after.position_m - before.position_m) / 2e-4;
    const Eigen::Vector3d fd_acceleration = (after.velocity_m_s - before.velocity_m_s) / 2e-4;
    max_velocity_error = std::max(max_velocity_error, (fd_velocity - now.velocity_m_s).norm());
    max_acceleration_error =
        std::max(max_acceleration_error, (fd_acceleration - now.acceleration_m_s2).norm());
    max_velocity_jump =
        std::max(max_velocity_jump, (now.velocity_m_s - previous.velocity_m_s).norm());
    const double fd_yaw_rate = geometry::WrapToPi(after.yaw_rad - before.yaw_rad) / 2e-4;
    ASSERT_NEAR(fd_yaw_rate, now.yaw_rate_rad_s, 1e-4) << "t=" << t;
    previous = now;
  }
  EXPECT_LT(max_velocity_error, 1e-4);
  EXPECT_LT(max_acceleration_error, 1e-2);
  // Peak acceleration 1.5 * dv / T_blend <= 1.5 * 1.6 / 2.4 = 1 m/s^2, so 2 mm/s per step.
  EXPECT_LT(max_velocity_jump, 2.1e-3);
}

TEST(BlendedPolylineTest, RestsOnEndsAndCruisesOnTheNominalLegs) {
  using Polyline = BlendedPolyline<1>;
  Polyline path({Polyline::Vector(0.0), Polyline::Vector(10.0), Polyline::Vector(4.0)}, {10.0, 6.0},
                2.0);
  EXPECT_DOUBLE_EQ(path.duration_s(), 18.0);
  EXPECT_DOUBLE_EQ(path.Evaluate(0.0).value(0), 0.0);
  EXPECT_DOUBLE_EQ(path.Evaluate(18.0).value(0), 4.0);
  EXPECT_DOUBLE_EQ(path.Evaluate(18.0).rate(0), 0.0);
  // Knot 0 at 1 s: after the start blend (2 s) the path is on the nominal line 1 m/s.
  EXPECT_NEAR(path.Evaluate(2.0).value(0), 1.0, 1e-12);
  EXPECT_NEAR(path.Evaluate(5.0).value(0), 4.0, 1e-12);
  EXPECT_NEAR(path.Evaluate(5.0).rate(0), 1.0, 1e-12);
  // Second leg: -1 m/s from 10 at t = 11 s; at 13 s the corner blend is over.
  EXPECT_NEAR(path.Evaluate(13.0).value(0), 8.0, 1e-12);
  EXPECT_NEAR(path.Evaluate(13.0).rate(0), -1.0, 1e-12);
  // Inside the corner blend the rate passes through the mean of the two legs.
  EXPECT_NEAR(path.Evaluate(11.0).rate(0), 0.0, 1e-12);
}

TEST(CylinderPathTest, HelixStaysOnTheCylinderFacingTheAxis) {
  const double radius_m = 4.0;
  const CylinderPath helix =
      CylinderPath::Helix(radius_m, 0.3, 0.5, 2.0, 4.5, geometry::DegToRad(5.0), TestLimits());
  double max_radius_error_m = 0.0;
  double max_yaw_error_rad = 0.0;
  for (double t = 0.0; t <= helix.duration_s(); t += kStep_s) {
    const geometry::PoseSetpoint s = helix.Evaluate(t);
    max_radius_error_m =
        std::max(max_radius_error_m, std::abs(s.position_m.head<2>().norm() - radius_m));
    max_yaw_error_rad =
        std::max(max_yaw_error_rad,
                 std::abs(geometry::WrapToPi(s.yaw_rad - geometry::YawFacingAxis(s.position_m))));
    ASSERT_NEAR(s.pitch_rad, geometry::DegToRad(5.0), 1e-12);
  }
  EXPECT_LT(max_radius_error_m, 1e-3);
  EXPECT_LT(max_yaw_error_rad, 1e-9);
}

TEST(CylinderPathTest, HelixCoversItsHeightInItsRotationsAtTheAngularVelocity) {
  const MotionLimits limits = TestLimits();
  const double rotations = 10.0;
  const double height_m = 4.5;
  const CylinderPath helix = CylinderPath::Helix(4.0, 0.0, 0.5, rotations, height_m, 0.0, limits);
  // 10 rotations at 0.2 rad/s: 314.16 s of nominal flight plus one blend window.
  const double nominal_s = 2 * kPi * rotations / limits.angular_velocity_rad_s;
  EXPECT_NEAR(helix.duration_s(), nominal_s + limits.blend_time_s, 1e-9);
  const geometry::PoseSetpoint end = helix.Evaluate(helix.duration_s());
  EXPECT_NEAR(end.position_m.z(), 0.5 + height_m, 1e-9);
  EXPECT_NEAR(end.position_m.x(), 4.0, 1e-9);
  EXPECT_NEAR(end.position_m.y(), 0.0, 1e-9);
  EXPECT_EQ(end.velocity_m_s.norm(), 0.0);
  // Cruise: exactly omega about the axis and the climb rate H * omega / (2 pi N).
  const geometry::PoseSetpoint mid = helix.Evaluate(0.5 * helix.duration_s());
  EXPECT_NEAR(mid.yaw_rate_rad_s, 0.2, 1e-12);
  EXPECT_NEAR(mid.velocity_m_s.z(), height_m / nominal_s, 1e-12);
  EXPECT_NEAR(mid.velocity_m_s.head<2>().norm(), 0.8, 1e-12);
  // Centripetal acceleration omega^2 r towards the axis while cruising.
  EXPECT_NEAR(mid.acceleration_m_s2.head<2>().norm(), 0.2 * 0.2 * 4.0, 1e-12);
  EXPECT_LT(mid.acceleration_m_s2.head<2>().dot(mid.position_m.head<2>()), 0.0);
  // Count the turns: unwrap the bearing along the flight.
  double turned_rad = 0.0;
  double previous = 0.0;
  const int samples = static_cast<int>(helix.duration_s() / 0.1) + 1;
  for (int i = 0; i <= samples; ++i) {
    const Eigen::Vector3d p = helix.Evaluate(std::min(0.1 * i, helix.duration_s())).position_m;
    const double bearing = std::atan2(p.y(), p.x());
    turned_rad += geometry::WrapToPi(bearing - previous);
    previous = bearing;
  }
  EXPECT_NEAR(turned_rad, 2 * kPi * rotations, 1e-6);
}

TEST(CylinderPathTest, HelixVelocityAndAccelerationAreContinuous) {
  const CylinderPath helix = CylinderPath::Helix(4.0, 1.0, 0.5, 1.0, 4.5, 0.0, TestLimits());
  ExpectSmooth([&](double t) { return helix.Evaluate(t); }, helix.duration_s());
}

TEST(CylinderPathTest, ThroughWaypointsDwellsAtRestOnEachAndStaysOnTheCylinder) {
  const MotionLimits limits = TestLimits();
  const std::vector<CylinderWaypoint> waypoints = {
      {0.0, 1.0, 0.0, 0.0}, {1.5, 2.0, 0.17, 2.0}, {-0.5, 0.8, 0.1, 2.0}, {-0.4, 3.0, 0.0, 0.0}};
  const CylinderPath path = CylinderPath::Through(4.0, waypoints, limits);
  for (int k = 1; k <= 2; ++k) {
    const double arrival_s = path.ArrivalTime_s(k);
    for (double dt = 0.0; dt <= 2.0; dt += 0.5) {
      const geometry::PoseSetpoint s = path.Evaluate(arrival_s + dt);
      EXPECT_NEAR(s.position_m.x(), 4.0 * std::cos(waypoints[k].theta_rad), 1e-9);
      EXPECT_NEAR(s.position_m.y(), 4.0 * std::sin(waypoints[k].theta_rad), 1e-9);
      EXPECT_NEAR(s.position_m.z(), waypoints[k].z_m, 1e-9);
      EXPECT_NEAR(s.pitch_rad, waypoints[k].pitch_rad, 1e-12);
      EXPECT_NEAR(s.velocity_m_s.norm(), 0.0, 1e-12);
    }
  }
  for (double t = 0.0; t <= path.duration_s(); t += kStep_s) {
    ASSERT_NEAR(path.Evaluate(t).position_m.head<2>().norm(), 4.0, 1e-3);
  }
  ExpectSmooth([&](double t) { return path.Evaluate(t); }, path.duration_s());
  // Leg 1 (1.5 rad at 0.2 rad/s = 7.5 s) is limited by omega: it cruises at exactly omega.
  const double mid_leg_s = 0.5 * (path.ArrivalTime_s(0) + path.ArrivalTime_s(1));
  EXPECT_NEAR(path.Evaluate(mid_leg_s).yaw_rate_rad_s, 0.2, 1e-12);
}

TEST(LinePathTest, ReachesEachWaypointTakingTheShorterYawTurn) {
  const std::vector<LineWaypoint> waypoints = {
      {Eigen::Vector3d(4, 0, 0), geometry::DegToRad(170.0), 0.0},
      {Eigen::Vector3d(4, 0, 0.5), geometry::DegToRad(-170.0), 0.1},
      {Eigen::Vector3d(5, 1, 0.5), geometry::DegToRad(-170.0), 0.1}};
  const LinePath path = LinePath::Through(waypoints, TestLimits());
  const geometry::PoseSetpoint end = path.Evaluate(path.duration_s());
  EXPECT_NEAR((end.position_m - Eigen::Vector3d(5, 1, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(geometry::WrapToPi(end.yaw_rad - geometry::DegToRad(-170.0)), 0.0, 1e-12);
  // The 20 deg turn through 180 deg: the yaw never passes 0.
  for (double t = 0.0; t <= path.duration_s(); t += 0.05) {
    ASSERT_GT(std::abs(path.Evaluate(t).yaw_rad), geometry::DegToRad(169.0));
  }
  ExpectSmooth([&](double t) { return path.Evaluate(t); }, path.duration_s());
}

TEST(TrajectoryTest, HoldsBetweenPathsAndJoinsContinuously) {
  geometry::PoseSetpoint start;
  start.position_m = Eigen::Vector3d(4, 0, 0);
  start.yaw_rad = kPi;
  Trajectory trajectory(start);
  const MotionLimits limits = TestLimits();
  trajectory.Append(
      LinePath::Through(
          {{Eigen::Vector3d(4, 0, 0), kPi, 0.0}, {Eigen::Vector3d(4, 0, 0.5), kPi, 0.0}}, limits),
      1.0);
  const double helix_start_s = trajectory.Append(
      CylinderPath::Helix(4.0, 0.0, 0.5, 1.0, 2.0, 0.0, limits), trajectory.end_time_s() + 3.0);
  EXPECT_EQ(trajectory.At(0.5).position_m, start.position_m);
  EXPECT_NEAR((trajectory.At(helix_start_s - 1.0).position_m - Eigen::Vector3d(4, 0, 0.5)).norm(),
              0.0, 1e-12);
  EXPECT_NEAR(trajectory.EndSetpoint().position_m.z(), 2.5, 1e-12);
  ExpectSmooth([&](double t) { return trajectory.At(t); }, trajectory.end_time_s());
}

TEST(CylinderPathTest, StopFromAMovingSetpointIsSmoothAndComesToRest) {
  const MotionLimits limits = TestLimits();
  geometry::PoseSetpoint start;
  start.position_m = Eigen::Vector3d(4, 0, 0.5);
  start.yaw_rad = kPi;
  Trajectory trajectory(start);
  trajectory.Append(CylinderPath::Helix(4.0, 0.0, 0.5, 3.0, 4.5, 0.1, limits), 0.0);
  const double cut_s = 40.0;  // cruising
  const geometry::PoseSetpoint at_cut = trajectory.At(cut_s);
  trajectory.ReplaceFrom(cut_s, CylinderPath::StopFrom(4.0, at_cut, limits));
  EXPECT_NEAR(trajectory.end_time_s(), cut_s + limits.blend_time_s, 1e-12);
  // Half the blend at the cruise rates: 1.2 s * 0.2 rad/s further round.
  const geometry::PoseSetpoint end = trajectory.EndSetpoint();
  const double turned_rad =
      geometry::WrapToPi(std::atan2(end.position_m.y(), end.position_m.x()) -
                         std::atan2(at_cut.position_m.y(), at_cut.position_m.x()));
  EXPECT_NEAR(turned_rad, 0.5 * limits.blend_time_s * 0.2, 1e-9);
  EXPECT_NEAR(end.position_m.z() - at_cut.position_m.z(),
              0.5 * limits.blend_time_s * at_cut.velocity_m_s.z(), 1e-9);
  EXPECT_EQ(end.velocity_m_s.norm(), 0.0);
  EXPECT_NEAR(end.pitch_rad, 0.1, 1e-12);
  for (double t = cut_s; t <= trajectory.end_time_s(); t += kStep_s) {
    ASSERT_NEAR(trajectory.At(t).position_m.head<2>().norm(), 4.0, 1e-9);
  }
  ExpectSmooth([&](double t) { return trajectory.At(t); }, trajectory.end_time_s());
}

}  // namespace
}  // namespace uavrecon::planner
