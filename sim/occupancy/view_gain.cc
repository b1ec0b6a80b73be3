#include "sim/occupancy/view_gain.h"

#include <algorithm>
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

double CloseStructureShare(std::span<const Eigen::Vector3d> occupied_m, double resolution_m,
                           const geometry::StereoCameraModel& camera, const Eigen::Isometry3d& T_world_camera,
                           double close_range_m, int cell_px) {
  const int columns = std::max(1, camera.width_px / cell_px);
  const int rows = std::max(1, camera.height_px / cell_px);
  std::vector<char> covered(static_cast<size_t>(columns) * rows, 0);
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  const double close_squared = close_range_m * close_range_m;
  for (const Eigen::Vector3d& centre : occupied_m) {
    const Eigen::Vector3d p = T_camera_world * centre;
    if (p.z() <= 0.0 || p.squaredNorm() > close_squared) continue;
    const Eigen::Vector2d pixel = camera.Project(p);
    // The voxel's footprint: its edge seen at its depth, at least one pixel.
    const double half_px = std::max(0.5, 0.5 * camera.fx_px * resolution_m / p.z());
    const int c0 = static_cast<int>(std::floor((pixel.x() - half_px) / cell_px));
    const int c1 = static_cast<int>(std::floor((pixel.x() + half_px) / cell_px));
    const int r0 = static_cast<int>(std::floor((pixel.y() - half_px) / cell_px));
    const int r1 = static_cast<int>(std::floor((pixel.y() + half_px) / cell_px));
    for (int r = std::max(r0, 0); r <= std::min(r1, rows - 1); ++r) {
      for (int c = std::max(c0, 0); c <= std::min(c1, columns - 1); ++c) covered[r * columns + c] = 1;
    }
  }
  return static_cast<double>(std::count(covered.begin(), covered.end(), 1)) / covered.size();
}

std::vector<Eigen::Vector3d> OccupiedCentres(const OccupancyGrid& grid) {
  std::vector<Eigen::Vector3d> centres;
  const Eigen::Vector3i& size = grid.size();
  for (int k = 0; k < size.z(); ++k) {
    for (int j = 0; j < size.y(); ++j) {
      for (int i = 0; i < size.x(); ++i) {
        if (grid.At({i, j, k}) == VoxelState::kOccupied) centres.push_back(grid.Centre_m({i, j, k}));
      }
    }
  }
  return centres;
}

}  // namespace uavrecon::occupancy
