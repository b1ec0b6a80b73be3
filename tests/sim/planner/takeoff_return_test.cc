#include "sim/planner/takeoff_return.h"

#include <cmath>
#include <numbers>
#include <variant>

#include <gtest/gtest.h>

#include "sim/geometry/pose.h"
#include "sim/planner/planner_spec.h"
#include "sim/spec/defaults.h"

namespace uavrecon::planner {
namespace {

MotionLimits Limits() { return LimitsForRadius(spec::DefaultMissionSpec().planner(), 4.0); }

TEST(TakeOffReturnTest, TheTakeOffLiftsThenMovesOntoTheCylinderFacingTheAxis) {
  // From 6 m out on the -y axis, on the ground.
  const Eigen::Vector3d start_m(0.0, -6.0, 0.0);
  const LinePath path = TakeOffPath(start_m, 0.3, 0.5, 4.0, 0.1, Limits());
  const geometry::PoseSetpoint end = path.Evaluate(path.duration_s());
  EXPECT_NEAR(end.position_m.x(), 0.0, 1e-9);
  EXPECT_NEAR(end.position_m.y(), -4.0, 1e-9);
  EXPECT_NEAR(end.position_m.z(), 0.5, 1e-9);
  EXPECT_NEAR(end.yaw_rad, geometry::YawFacingAxis(end.position_m), 1e-9);
  EXPECT_NEAR(end.pitch_rad, 0.1, 1e-9);
  // The lift comes first: straight up above the start.
  const geometry::PoseSetpoint early = path.Evaluate(0.25 * path.duration_s());
  EXPECT_NEAR(early.position_m.head<2>().norm(), 6.0, 1e-6);
}

TEST(TakeOffReturnTest, TheReturnGoesRoundTheShorterWayAndLandsAtTheStart) {
  const Eigen::Vector3d start_m(4.0, 0.0, 0.0);
  geometry::PoseSetpoint from;
  from.position_m = Eigen::Vector3d(4.0 * std::cos(2.0), 4.0 * std::sin(2.0), 3.0);  // 2 rad round
  from.yaw_rad = geometry::YawFacingAxis(from.position_m);
  from.pitch_rad = 0.2;
  const std::vector<Trajectory::Path> paths = ReturnPaths(from, start_m, std::numbers::pi, 0.5, 4.0, Limits());
  ASSERT_EQ(paths.size(), 2u);  // along the cylinder, then down
  const auto& along = std::get<CylinderPath>(paths[0]);
  const geometry::PoseSetpoint on_cylinder = along.Evaluate(along.duration_s());
  EXPECT_NEAR(on_cylinder.position_m.x(), 4.0, 1e-9);
  EXPECT_NEAR(on_cylinder.position_m.z(), 0.5, 1e-9);
  EXPECT_NEAR(on_cylinder.pitch_rad, 0.0, 1e-9);
  // The shorter way from +2 rad to 0 is clockwise: half way it is near +1 rad, not -2.
  const geometry::PoseSetpoint half = along.Evaluate(0.5 * along.duration_s());
  EXPECT_GT(std::atan2(half.position_m.y(), half.position_m.x()), 0.5);
  const auto& down = std::get<LinePath>(paths[1]);
  EXPECT_LT((down.Evaluate(down.duration_s()).position_m - start_m).norm(), 1e-9);
  EXPECT_NEAR(BearingAbout(Eigen::Vector3d::Zero(), 0.7), 0.7, 1e-12);  // on the axis: the fallback
}

}  // namespace
}  // namespace uavrecon::planner
