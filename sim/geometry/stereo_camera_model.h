// The ideal rectified pinhole stereo pair that the renderer draws and SLAM is given: one type
// for both (sim/camera makes it from the spec, sim/slam only reads it).
//
// The left camera is the reference; the right camera sits `baseline_m` along the left camera's
// +x axis with the same orientation and intrinsics, so a point at depth Z appears in the right
// image shifted left by the disparity fx * baseline / Z. Pixel (u, v) has its centre at integer
// coordinates; (0, 0) is the top-left pixel's centre.
#ifndef UAVRECON_SIM_GEOMETRY_STEREO_CAMERA_MODEL_H_
#define UAVRECON_SIM_GEOMETRY_STEREO_CAMERA_MODEL_H_

#include <Eigen/Core>

namespace uavrecon::geometry {

struct StereoCameraModel {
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
  // fx * baseline: disparity (px) times depth (m).
  double bf() const { return fx_px * baseline_m; }
};

}  // namespace uavrecon::geometry

#endif  // UAVRECON_SIM_GEOMETRY_STEREO_CAMERA_MODEL_H_
