#include "sim/known_model/sample_visibility.h"

#include <cmath>

#include "base/check.h"

namespace uavrecon::known_model {
namespace {

bool InsideImage(const geometry::StereoCameraModel& camera, const Eigen::Vector2d& pixel, double left_px,
                 double border_px) {
  return pixel.x() >= left_px && pixel.x() <= camera.width_px - 1 - border_px && pixel.y() >= border_px &&
         pixel.y() <= camera.height_px - 1 - border_px;
}

// Whether the surface at `point_m` with unit `normal` faces the camera at `centre_m` (x axis
// `camera_x`) within the slants allowed along and across the image rows.
bool SlantAllowed(const Eigen::Vector3d& point_m, const Eigen::Vector3d& normal, const Eigen::Vector3d& centre_m,
                  const Eigen::Vector3d& camera_x, const SampleVisibilityOptions& options) {
  const Eigen::Vector3d sight = (point_m - centre_m).normalized();
  const double facing = -normal.dot(sight);
  if (facing <= 0.0) return false;
  const Eigen::Vector3d along = (camera_x - camera_x.dot(sight) * sight).normalized();
  const Eigen::Vector3d across = sight.cross(along);
  return std::atan2(std::abs(normal.dot(along)), facing) <= options.max_slant_along_rows_rad &&
         std::atan2(std::abs(normal.dot(across)), facing) <= options.max_slant_across_rows_rad;
}

}  // namespace

std::vector<int> VisibleSamples(const world::Scene& scene, std::span<const Eigen::Vector3f> points_m,
                                std::span<const Eigen::Vector3f> normals, const geometry::StereoCameraModel& camera,
                                const Eigen::Isometry3d& T_world_left, const SampleVisibilityOptions& options) {
  UAVRECON_CHECK(points_m.size() == normals.size());
  const Eigen::Isometry3d T_left_world = T_world_left.inverse();
  const Eigen::Vector3d left_centre_m = T_world_left.translation();
  const Eigen::Vector3d right_centre_m = T_world_left * Eigen::Vector3d(camera.baseline_m, 0.0, 0.0);
  const Eigen::Vector3d camera_x = T_world_left.linear().col(0);
  std::vector<int> visible;
  for (size_t i = 0; i < points_m.size(); ++i) {
    const Eigen::Vector3d point_m = points_m[i].cast<double>();
    const Eigen::Vector3d in_left = T_left_world * point_m;
    if (in_left.z() < options.min_depth_m || in_left.z() > options.max_depth_m) continue;
    if (in_left.norm() > options.max_distance_m) continue;
    const Eigen::Vector3d in_right = in_left - Eigen::Vector3d(camera.baseline_m, 0.0, 0.0);
    if (!InsideImage(camera, camera.Project(in_left), options.left_band_px, options.border_px) ||
        !InsideImage(camera, camera.Project(in_right), options.border_px, options.border_px)) {
      continue;
    }
    const Eigen::Vector3d normal = normals[i].cast<double>();
    if (!SlantAllowed(point_m, normal, left_centre_m, camera_x, options) ||
        !SlantAllowed(point_m, normal, right_centre_m, camera_x, options)) {
      continue;
    }
    if (scene.SegmentBlocked(left_centre_m, point_m, options.occlusion_clearance_m) ||
        scene.SegmentBlocked(right_centre_m, point_m, options.occlusion_clearance_m)) {
      continue;
    }
    visible.push_back(static_cast<int>(i));
  }
  return visible;
}

}  // namespace uavrecon::known_model
