// Shared helpers of the vehicle tests: specs, reference trajectories and error measures.
#ifndef UAVRECON_TESTS_SIM_VEHICLE_FLIGHT_HELPERS_H_
#define UAVRECON_TESTS_SIM_VEHICLE_FLIGHT_HELPERS_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"
#include "sim/geometry/setpoint.h"
#include "sim/spec/defaults.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::vehicle::testing {

// The default vehicle starting at `position_m` (body centre) with the given yaw, no wind.
inline uavrecon::v1::VehicleSpec DefaultVehicleAt(const Eigen::Vector3d& position_m,
                                                  double yaw_deg = 0.0, double pitch_deg = 0.0) {
  uavrecon::v1::VehicleSpec spec = spec::DefaultMissionSpec().vehicle();
  auto* start = spec.mutable_start_pose();
  start->mutable_position_m()->set_x(position_m.x());
  start->mutable_position_m()->set_y(position_m.y());
  start->mutable_position_m()->set_z(position_m.z());
  start->set_yaw_deg(yaw_deg);
  start->set_pitch_deg(pitch_deg);
  return spec;
}

inline geometry::PoseSetpoint HoldAt(const Eigen::Vector3d& position_m, double yaw_rad = 0.0,
                                     double pitch_rad = 0.0) {
  geometry::PoseSetpoint setpoint;
  setpoint.position_m = position_m;
  setpoint.yaw_rad = yaw_rad;
  setpoint.pitch_rad = pitch_rad;
  return setpoint;
}

// Helix about the world z axis, facing the axis, with full feed-forward.
struct Helix {
  double radius_m = 4.0;
  double angular_rate_rad_s = 0.2;
  double climb_rate_m_s = 0.2;
  double start_height_m = 2.0;

  geometry::PoseSetpoint At(double time_s) const {
    const double angle_rad = angular_rate_rad_s * time_s;
    const double c = std::cos(angle_rad);
    const double s = std::sin(angle_rad);
    const double w = angular_rate_rad_s;
    geometry::PoseSetpoint setpoint;
    setpoint.position_m = {radius_m * c, radius_m * s, start_height_m + climb_rate_m_s * time_s};
    setpoint.velocity_m_s = {-radius_m * w * s, radius_m * w * c, climb_rate_m_s};
    setpoint.acceleration_m_s2 = {-radius_m * w * w * c, -radius_m * w * w * s, 0.0};
    setpoint.yaw_rad = geometry::WrapToPi(angle_rad + std::numbers::pi);
    setpoint.yaw_rate_rad_s = w;
    return setpoint;
  }
};

// Heading of the body x axis projected on the ground plane.
inline double YawOf(const Eigen::Quaterniond& orientation) {
  const Eigen::Vector3d forward = orientation * Eigen::Vector3d::UnitX();
  return std::atan2(forward.y(), forward.x());
}

// Angle between the attained and the commanded body orientation.
inline double AttitudeErrorRad(const Eigen::Quaterniond& orientation,
                               const geometry::PoseSetpoint& setpoint) {
  const Eigen::Quaterniond desired(
      geometry::BodyRotationFromYawPitch(setpoint.yaw_rad, setpoint.pitch_rad));
  return orientation.angularDistance(desired);
}

}  // namespace uavrecon::vehicle::testing

#endif  // UAVRECON_TESTS_SIM_VEHICLE_FLIGHT_HELPERS_H_
