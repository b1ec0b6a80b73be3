// Frames and poses shared by world, camera, vehicle and planner (docs/architecture.md, "Conventions"):
// world z-up right-handed; body frame FLU (x forward, y left, z up); camera optical frame
// z forward, x right, y down. `T_a_b` maps b coordinates into a.
#ifndef UAVRECON_SIM_GEOMETRY_POSE_H_
#define UAVRECON_SIM_GEOMETRY_POSE_H_

#include <Eigen/Geometry>

namespace uavrecon::geometry {

// Body orientation for a heading and a pitch: R = Rz(yaw) * Ry(pitch). In FLU a positive
// rotation about +y turns the nose down, so positive pitch looks down (thesis 4.2 sense).
inline Eigen::Matrix3d BodyRotationFromYawPitch(double yaw_rad, double pitch_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

// Rotation from the camera optical frame to the FLU body frame for a camera looking along
// body +x: optical z = body x, optical x = -body y, optical y = -body z.
inline Eigen::Matrix3d RotationBodyFromOptical() {
  Eigen::Matrix3d r;
  r << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  return r;
}

// Yaw (about world z) that points body +x from `position` towards the world z axis.
inline double YawFacingAxis(const Eigen::Vector3d& position_m) {
  return std::atan2(-position_m.y(), -position_m.x());
}

}  // namespace uavrecon::geometry

#endif  // UAVRECON_SIM_GEOMETRY_POSE_H_
