// The part of the world a mission's dense model is built in (dense_mapper.h), and the crop of
// each keyframe's depth to it.
#ifndef UAVRECON_SIM_DENSE_FUSION_REGION_H_
#define UAVRECON_SIM_DENSE_FUSION_REGION_H_

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "sim/geometry/stereo_camera_model.h"

namespace uavrecon::dense {

// The part of the world the model is built in: a z-axis cylinder (the planner's crop box,
// thesis 3.3). Depths landing outside it are not fused or kept, so the ground around the
// object costs neither time nor memory.
struct FusionRegion {
  double radius_m = 1e9;
  double min_z_m = -1e9, max_z_m = 1e9;
  bool Contains(const Eigen::Vector3d& p_world) const {
    return p_world.head<2>().norm() < radius_m && p_world.z() > min_z_m && p_world.z() < max_z_m;
  }
};

// Zeroes the depths of `depth_m` (CV_32FC1 metres along the optical axis of `camera`; 0 or
// less where there is none, left as they are) whose points, put in the world by
// `T_world_camera`, the region does not contain: for every pixel exactly what
// region.Contains(T_world_camera * p_camera) says, with p_camera = ((x - cx) / fx * z,
// (y - cy) / fy * z, z), computed faster. NaN depths are zeroed.
void KeepInsideRegion(const FusionRegion& region, const geometry::StereoCameraModel& camera,
                      const Eigen::Isometry3d& T_world_camera, cv::Mat* depth_m);

}  // namespace uavrecon::dense

#endif  // UAVRECON_SIM_DENSE_FUSION_REGION_H_
