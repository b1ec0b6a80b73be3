#include "sim/vehicle/controller.h"

#include <algorithm>

#include "sim/geometry/pose.h"

namespace uavrecon::vehicle {
namespace {

Eigen::Vector3d Vee(const Eigen::Matrix3d& skew) {
  return Eigen::Vector3d(skew(2, 1), skew(0, 2), skew(1, 0));
}

Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d skew;
  skew << 0, -v.z(), v.y(),  //
      v.z(), 0, -v.x(),      //
      -v.y(), v.x(), 0;
  return skew;
}

}  // namespace

PoseController::PoseController(const ControlModel& model, const ControllerGains& gains)
    : model_(model), gains_(gains) {
  const double w = gains.attitude_natural_frequency_rad_s;
  attitude_gain_n_m_rad_ = model.inertia_kg_m2 * (w * w);
  rate_gain_n_m_s_rad_ = model.inertia_kg_m2 * (2.0 * gains.attitude_damping_ratio * w);
}

Eigen::Matrix3d PoseController::DesiredRotation(const geometry::PoseSetpoint& setpoint) {
  return geometry::BodyRotationFromYawPitch(setpoint.yaw_rad, setpoint.pitch_rad);
}

Eigen::Vector3d PoseController::AttitudeError(const Eigen::Matrix3d& rotation,
                                              const Eigen::Matrix3d& desired_rotation) {
  return 0.5 *
         Vee(desired_rotation.transpose() * rotation - rotation.transpose() * desired_rotation);
}

WrenchCommand PoseController::Compute(const RigidBodyState& state,
                                      const geometry::PoseSetpoint& setpoint, double dt_s,
                                      bool integrate) {
  // Translation, world frame.
  const Eigen::Vector3d position_error_m = state.position_m - setpoint.position_m;
  const Eigen::Vector3d velocity_error_m_s = state.velocity_m_s - setpoint.velocity_m_s;
  if (integrate && position_error_m.norm() < gains_.integral_zone_m) {
    integral_m_s_ = (integral_m_s_ + dt_s * position_error_m)
                        .cwiseMax(-gains_.integral_limit_m_s)
                        .cwiseMin(gains_.integral_limit_m_s);
  }
  const Eigen::Vector3d acceleration_m_s2 =
      setpoint.acceleration_m_s2 - gains_.position_gain_1_s2 * position_error_m -
      gains_.velocity_gain_1_s * velocity_error_m_s - gains_.integral_gain_1_s3 * integral_m_s_;
  const Eigen::Vector3d correction_world_n =
      model_.mass_kg * acceleration_m_s2 + model_.linear_drag_n_s_m * setpoint.velocity_m_s;
  const Eigen::Vector3d weight_world_n(0.0, 0.0, model_.mass_kg * model_.gravity_m_s2);

  // Rotation, body frame (Lee et al. 2010, eq. 16).
  const Eigen::Matrix3d& rotation = state.rotation;
  const Eigen::Matrix3d desired = DesiredRotation(setpoint);
  const Eigen::Vector3d desired_rate_rad_s =
      desired.transpose() * Eigen::Vector3d(0.0, 0.0, setpoint.yaw_rate_rad_s);
  const Eigen::Matrix3d relative = rotation.transpose() * desired;
  const Eigen::Vector3d desired_rate_body_rad_s = relative * desired_rate_rad_s;
  const Eigen::Vector3d& omega = state.angular_velocity_rad_s;
  const Eigen::Vector3d attitude_error = AttitudeError(rotation, desired);
  const Eigen::Vector3d rate_error_rad_s = omega - desired_rate_body_rad_s;
  const Eigen::Vector3d inertia = model_.inertia_kg_m2;
  const Eigen::Vector3d angular_momentum = inertia.cwiseProduct(omega);

  WrenchCommand command;
  command.weight_force_n = rotation.transpose() * weight_world_n;
  command.correction_force_n = rotation.transpose() * correction_world_n;
  command.torque_n_m = -attitude_gain_n_m_rad_.cwiseProduct(attitude_error) -
                       rate_gain_n_m_s_rad_.cwiseProduct(rate_error_rad_s) +
                       omega.cross(angular_momentum) -
                       inertia.cwiseProduct(Hat(omega) * desired_rate_body_rad_s) +
                       model_.angular_drag_n_m_s_rad * desired_rate_body_rad_s;
  return command;
}

}  // namespace uavrecon::vehicle
