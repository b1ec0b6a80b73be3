// The stereo camera of the spec: its intrinsics (geometry::StereoCameraModel, shared with SLAM)
// and its mount on the vehicle.
#ifndef UAVRECON_SIM_CAMERA_STEREO_CAMERA_H_
#define UAVRECON_SIM_CAMERA_STEREO_CAMERA_H_

#include <Eigen/Geometry>

#include "sim/geometry/stereo_camera_model.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::camera {

// fx = fy = (width / 2) / tan(hfov / 2), principal point at the image centre.
geometry::StereoCameraModel IntrinsicsFromSpec(const uavrecon::v1::CameraSpec& spec);

// Pose of the left camera's optical frame in the FLU body frame: the mount offset, then the
// mount pitch (positive looks down), then the optical axes (z forward, x right, y down).
Eigen::Isometry3d CameraMountFromSpec(const uavrecon::v1::CameraSpec& spec);

}  // namespace uavrecon::camera

#endif  // UAVRECON_SIM_CAMERA_STEREO_CAMERA_H_
