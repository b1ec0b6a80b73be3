#include "sim/camera/stereo_camera.h"

#include <cmath>

#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"

namespace uavrecon::camera {

geometry::StereoCameraModel IntrinsicsFromSpec(const uavrecon::v1::CameraSpec& spec) {
  geometry::StereoCameraModel k;
  k.width_px = spec.width_px();
  k.height_px = spec.height_px();
  k.fx_px = 0.5 * spec.width_px() / std::tan(0.5 * geometry::DegToRad(spec.horizontal_fov_deg()));
  k.fy_px = k.fx_px;
  k.cx_px = 0.5 * (spec.width_px() - 1);
  k.cy_px = 0.5 * (spec.height_px() - 1);
  k.baseline_m = spec.baseline_m();
  return k;
}

Eigen::Isometry3d CameraMountFromSpec(const uavrecon::v1::CameraSpec& spec) {
  Eigen::Isometry3d T_body_camera = Eigen::Isometry3d::Identity();
  T_body_camera.translation() =
      Eigen::Vector3d(spec.mount_offset_m().x(), spec.mount_offset_m().y(), spec.mount_offset_m().z());
  T_body_camera.linear() =
      geometry::BodyRotationFromYawPitch(0.0, geometry::DegToRad(spec.mount_pitch_deg())) *
      geometry::RotationBodyFromOptical();
  return T_body_camera;
}

}  // namespace uavrecon::camera
