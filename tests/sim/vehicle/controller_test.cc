#include "sim/vehicle/controller.h"

#include <cmath>

#include "gtest/gtest.h"
#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"

namespace uavrecon::vehicle {
namespace {

using geometry::DegToRad;

ControlModel TestModel() {
  ControlModel model;
  model.mass_kg = 2.0;
  model.inertia_kg_m2 = {0.03, 0.03, 0.05};
  model.linear_drag_n_s_m = 0.25;
  return model;
}

TEST(PoseControllerTest, AtTheSetpointItOnlyHoldsTheWeightInTheBodyFrame) {
  PoseController controller(TestModel(), ControllerGains{});
  geometry::PoseSetpoint setpoint;
  setpoint.position_m = {1, 2, 3};
  setpoint.yaw_rad = 0.7;
  setpoint.pitch_rad = DegToRad(30.0);
  RigidBodyState state;
  state.position_m = setpoint.position_m;
  state.rotation = geometry::BodyRotationFromYawPitch(0.7, DegToRad(30.0));
  const WrenchCommand command = controller.Compute(state, setpoint, 0.002, true);
  const Eigen::Vector3d weight_world = state.rotation * command.weight_force_n;
  EXPECT_NEAR(weight_world.z(), 2.0 * 9.80665, 1e-12);
  EXPECT_NEAR(weight_world.head<2>().norm(), 0.0, 1e-12);
  // Pitched 30 deg nose down, the weight support points backwards in the body frame.
  EXPECT_NEAR(command.weight_force_n.x(), -2.0 * 9.80665 * std::sin(DegToRad(30.0)), 1e-12);
  EXPECT_NEAR(command.correction_force_n.norm(), 0.0, 1e-12);
  EXPECT_NEAR(command.torque_n_m.norm(), 0.0, 1e-12);
}

TEST(PoseControllerTest, LateralErrorGivesLateralForceWithoutTorque) {
  PoseController controller(TestModel(), ControllerGains{});
  geometry::PoseSetpoint setpoint;
  setpoint.position_m = {1, 0, 2};
  RigidBodyState state;
  state.position_m = {0, 0, 2};
  const WrenchCommand command = controller.Compute(state, setpoint, 0.002, false);
  EXPECT_NEAR(command.correction_force_n.x(), 2.0 * 9.0, 1e-12);  // m kp e
  EXPECT_NEAR(command.correction_force_n.y(), 0.0, 1e-12);
  EXPECT_NEAR(command.torque_n_m.norm(), 0.0, 1e-12);
}

TEST(PoseControllerTest, AttitudeErrorIsTheRotationVectorForSmallAngles) {
  const Eigen::Matrix3d desired = geometry::BodyRotationFromYawPitch(0.3, 0.1);
  const Eigen::Matrix3d actual =
      desired * Eigen::AngleAxisd(0.01, Eigen::Vector3d(1, 2, 2).normalized()).toRotationMatrix();
  const Eigen::Vector3d error = PoseController::AttitudeError(actual, desired);
  EXPECT_LT((error - 0.01 * Eigen::Vector3d(1, 2, 2).normalized()).norm(), 1e-6);
  // The restoring torque opposes the error.
  PoseController controller(TestModel(), ControllerGains{});
  geometry::PoseSetpoint setpoint;
  setpoint.yaw_rad = 0.3;
  setpoint.pitch_rad = 0.1;
  RigidBodyState state;
  state.rotation = actual;
  const WrenchCommand command = controller.Compute(state, setpoint, 0.002, false);
  EXPECT_LT(command.torque_n_m.dot(error), 0.0);
}

TEST(PoseControllerTest, IntegralIsClampedAndFrozenOnRequest) {
  PoseController controller(TestModel(), ControllerGains{});
  geometry::PoseSetpoint setpoint;
  RigidBodyState state;
  state.position_m = {0.05, 0, 0};
  for (int i = 0; i < 1000; ++i) controller.Compute(state, setpoint, 0.002, true);
  EXPECT_NEAR(controller.position_error_integral_m_s().x(), 0.1, 1e-12);
  for (int i = 0; i < 10000; ++i) controller.Compute(state, setpoint, 0.002, true);
  EXPECT_DOUBLE_EQ(controller.position_error_integral_m_s().x(), 0.5);  // clamped
  state.position_m = {-0.05, 0, 0};
  controller.Compute(state, setpoint, 0.002, false);  // frozen on request
  EXPECT_DOUBLE_EQ(controller.position_error_integral_m_s().x(), 0.5);
  state.position_m = {-1.0, 0, 0};
  controller.Compute(state, setpoint, 0.002, true);  // outside the integral zone
  EXPECT_DOUBLE_EQ(controller.position_error_integral_m_s().x(), 0.5);
}

}  // namespace
}  // namespace uavrecon::vehicle
