// Rectified pinhole stereo camera model: intrinsics from the spec, mount on the vehicle.
//
// The left camera is the reference; the right camera sits `baseline_m` along the left camera's
// +x axis with the same orientation and intrinsics (an ideal rectified pair), so a point at
// depth Z appears in the right image shifted left by the disparity fx * baseline / Z.
// Pixel (u, v) has its centre at integer coordinates; (0, 0) is the top-left pixel's centre.
#ifndef UAVRECON_SIM_CAMERA_STEREO_CAMERA_H_
#define UAVRECON_SIM_CAMERA_STEREO_CAMERA_H_

#include <Eigen/Geometry>

#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::camera {

struct StereoIntrinsics {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0, fy_px = 0, cx_px = 0, cy_px = 0;
  double baseline_m = 0;

  // Pixel of a point given in the left camera's optical frame (z > 0 in front).
  Eigen::Vector2d Project(const Eigen::Vector3d& point_camera_m) const {
    return {fx_px * point_camera_m.x() / point_camera_m.z() + cx_px,
            fy_px * point_camera_m.y() / point_camera_m.z() + cy_px};
  }
  // Disparity (left u minus right u) of a point at depth `depth_m`.
  double Disparity_px(double depth_m) const { return fx_px * baseline_m / depth_m; }
};

// fx = fy = (width / 2) / tan(hfov / 2), principal point at the image centre.
StereoIntrinsics IntrinsicsFromSpec(const uavrecon::v1::CameraSpec& spec);

// Pose of the left camera's optical frame in the FLU body frame: the mount offset, then the
// mount pitch (positive looks down), then the optical axes (z forward, x right, y down).
Eigen::Isometry3d CameraMountFromSpec(const uavrecon::v1::CameraSpec& spec);

}  // namespace uavrecon::camera

#endif  // UAVRECON_SIM_CAMERA_STEREO_CAMERA_H_
