// The pose setpoint the planner writes and the vehicle's controller tracks.
#ifndef UAVRECON_SIM_GEOMETRY_SETPOINT_H_
#define UAVRECON_SIM_GEOMETRY_SETPOINT_H_

#include <Eigen/Core>

namespace uavrecon::geometry {

// A full pose setpoint in the world frame with feed-forward terms. Orientation is
// BodyRotationFromYawPitch(yaw_rad, pitch_rad) (pose.h); roll is always zero.
struct PoseSetpoint {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_m_s2 = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double yaw_rate_rad_s = 0.0;
  double pitch_rad = 0.0;
};

}  // namespace uavrecon::geometry

#endif  // UAVRECON_SIM_GEOMETRY_SETPOINT_H_
