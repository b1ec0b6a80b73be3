// Pose controller of the fully-actuated hexarotor: tracks a full PoseSetpoint (position,
// velocity, acceleration, yaw, yaw rate, pitch) on SE(3) from the TRUE rigid-body state (a real
// flight controller has its own state estimation; docs/architecture.md, "Dependency direction").
//
// Translation (world frame, m = mass, D = linear drag, g = gravity, z = world up):
//   e_p = p - p_d,   e_v = v - v_d,   i_p = integral of e_p (anti-windup: it only integrates
//   while |e_p| < integral_zone_m and the last command was not saturated, and each component
//   is clamped to +-integral_limit_m_s; so it trims steady offsets such as a constant wind
//   without winding up during large manoeuvres)
//   f_weight     = m g z
//   f_correction = m (a_d - kp e_p - kv e_v - ki i_p) + D v_d     (drag feed-forward)
// Both are rotated into the body frame (R^T f): the vehicle is fully actuated, so it does NOT
// tilt to make a lateral force; it holds the commanded attitude while it translates.
//
// Rotation (Lee, Leok, McClamroch, "Geometric tracking control of a quadrotor UAV on SE(3)",
// CDC 2010, eqs. 10-11 and 16), with R_d = Rz(yaw_d) Ry(pitch_d) (geometry::
// BodyRotationFromYawPitch) and the desired angular velocity Omega_d = R_d^T (0, 0, yaw_rate_d)
// (the pitch setpoint is treated as constant, and Omega_d's derivative as zero):
//   e_R = 1/2 vee(R_d^T R - R^T R_d),   e_W = W - R^T R_d Omega_d
//   tau = -K_R e_R - K_W e_W + W x J W - J (hat(W) R^T R_d Omega_d) + D_w R^T R_d Omega_d
// with K_R = J w_n^2 and K_W = 2 zeta w_n J (J = diag inertia, D_w = angular drag), which makes
// the linearised attitude error a critically damped second-order system for zeta = 1.
//
// Default gains (ControllerGains): kp = 9 1/s^2, kv = 6 1/s, ki = 2 1/s^3 (translation poles
// near -3 rad/s; Routh: kv kp = 54 > ki), attitude w_n = 12 rad/s, zeta = 1, which leaves the
// 0.03 s rotor lag (33 rad/s) outside the attitude loop's bandwidth.
//
// The output is a WrenchCommand in the body frame, split by saturation priority for
// ThrustAllocator (allocation.h). Thread-safety: one object per vehicle; Compute mutates the
// integral state, so an object needs external synchronisation. Deterministic.
#ifndef UAVRECON_SIM_VEHICLE_CONTROLLER_H_
#define UAVRECON_SIM_VEHICLE_CONTROLLER_H_

#include <Eigen/Core>

#include "sim/geometry/setpoint.h"
#include "sim/vehicle/allocation.h"

namespace uavrecon::vehicle {

struct ControllerGains {
  double position_gain_1_s2 = 9.0;  // kp
  double velocity_gain_1_s = 6.0;   // kv
  double integral_gain_1_s3 = 2.0;  // ki
  double integral_limit_m_s = 0.5;  // bound of each component of i_p
  double integral_zone_m = 0.1;     // integrate only while |e_p| is below this
  double attitude_natural_frequency_rad_s = 12.0;
  double attitude_damping_ratio = 1.0;
};

// The parameters of the vehicle the controller compensates for.
struct ControlModel {
  double mass_kg = 1.0;
  Eigen::Vector3d inertia_kg_m2 = Eigen::Vector3d::Ones();  // principal, FLU body axes
  double linear_drag_n_s_m = 0.0;
  double angular_drag_n_m_s_rad = 0.0;
  double gravity_m_s2 = 9.80665;
};

// True rigid-body state as the controller reads it.
struct RigidBodyState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();              // world
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();            // world
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();            // body -> world
  Eigen::Vector3d angular_velocity_rad_s = Eigen::Vector3d::Zero();  // body
};

class PoseController {
 public:
  PoseController(const ControlModel& model, const ControllerGains& gains);

  // The body wrench that drives `state` towards `setpoint`. Advances the error integral by
  // dt_s unless `integrate` is false (the vehicle passes false while its previous command was
  // saturated); the integral also holds while |e_p| >= integral_zone_m..
  WrenchCommand Compute(const RigidBodyState& state, const geometry::PoseSetpoint& setpoint,
                        double dt_s, bool integrate);

  // The desired attitude of `setpoint` and the attitude error e_R of `rotation` against it.
  static Eigen::Matrix3d DesiredRotation(const geometry::PoseSetpoint& setpoint);
  static Eigen::Vector3d AttitudeError(const Eigen::Matrix3d& rotation,
                                       const Eigen::Matrix3d& desired_rotation);

  const Eigen::Vector3d& position_error_integral_m_s() const { return integral_m_s_; }

 private:
  ControlModel model_;
  ControllerGains gains_;
  Eigen::Vector3d attitude_gain_n_m_rad_;
  Eigen::Vector3d rate_gain_n_m_s_rad_;
  Eigen::Vector3d integral_m_s_ = Eigen::Vector3d::Zero();
};

}  // namespace uavrecon::vehicle

#endif  // UAVRECON_SIM_VEHICLE_CONTROLLER_H_
