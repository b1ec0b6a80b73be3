#include "sim/occupancy/view_gain.h"

#include <cmath>

namespace uavrecon::occupancy {

std::vector<int> VisibleFrontier(const OccupancyGrid& grid, std::span<const FrontierVoxel> frontier,
                                 const geometry::StereoCameraModel& camera,
                                 const Eigen::Isometry3d& T_world_camera, const ViewGainOptions& options) {
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  const Eigen::Vector3d eye = T_world_camera.translation();
  const double min_cos = std::cos(options.max_incidence_rad);
  const double u_max = camera.width_px - 1 - options.image_margin_px;
  const double v_max = camera.height_px - 1 - options.image_margin_px;
  std::vector<int> visible;
  for (size_t i = 0; i < frontier.size(); ++i) {
    const FrontierVoxel& voxel = frontier[i];
    const Eigen::Vector3d to_eye = eye - voxel.centre_m;
    const double distance_m = to_eye.norm();
    if (distance_m < options.min_range_m || distance_m > options.max_range_m) continue;
    if (to_eye.dot(voxel.free_direction) < min_cos * distance_m) continue;
    const Eigen::Vector3d p_camera = T_camera_world * voxel.centre_m;
    if (p_camera.z() <= 0.0) continue;
    const Eigen::Vector2d pixel = camera.Project(p_camera);
    if (pixel.x() < options.image_margin_px || pixel.x() > u_max || pixel.y() < options.image_margin_px ||
        pixel.y() > v_max) {
      continue;
    }
    if (grid.Blocked(eye, voxel.centre_m)) continue;
    visible.push_back(static_cast<int>(i));
  }
  return visible;
}

}  // namespace uavrecon::occupancy
