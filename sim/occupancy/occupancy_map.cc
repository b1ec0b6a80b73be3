#include "sim/occupancy/occupancy_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <octomap/OcTree.h>

#include "absl/strings/str_format.h"

namespace uavrecon::occupancy {

absl::Status ValidateOccupancyOptions(const OccupancyOptions& options) {
  if (!(options.resolution_m >= 0.01 && options.resolution_m <= 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("occupancy resolution_m must be in [0.01, 1] m, got %g", options.resolution_m));
  }
  if (!(options.max_range_m > options.resolution_m && options.max_range_m <= 100.0)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "occupancy max_range_m must be in (resolution_m, 100] m, got %g", options.max_range_m));
  }
  if (options.pixel_step < 1 || options.pixel_step > 64) {
    return absl::InvalidArgumentError(
        absl::StrFormat("occupancy pixel_step must be in [1, 64], got %d", options.pixel_step));
  }
  return absl::OkStatus();
}

OccupancyGrid::OccupancyGrid(const Eigen::Vector3d& min_corner_m, const Eigen::Vector3i& size,
                             double resolution_m)
    : min_corner_m_(min_corner_m), size_(size.cwiseMax(0)), resolution_m_(resolution_m) {
  cells_.assign(static_cast<size_t>(size_.x()) * size_.y() * size_.z(), VoxelState::kUnknown);
}

void OccupancyGrid::Set(const Eigen::Vector3i& index, VoxelState state) {
  if (Contains(index)) cells_[Offset(index)] = state;
}

Eigen::Vector3i OccupancyGrid::IndexOf(const Eigen::Vector3d& point_m) const {
  const Eigen::Vector3d cell = ((point_m - min_corner_m_) / resolution_m_).array().floor();
  return cell.cast<int>();
}

Eigen::Vector3d OccupancyGrid::Centre_m(const Eigen::Vector3i& index) const {
  return min_corner_m_ + (index.cast<double>().array() + 0.5).matrix() * resolution_m_;
}

bool OccupancyGrid::Blocked(const Eigen::Vector3d& from_m, const Eigen::Vector3d& to_m) const {
  const Eigen::Vector3i target = IndexOf(to_m);
  Eigen::Vector3i cell = IndexOf(from_m);
  const Eigen::Vector3d direction = to_m - from_m;
  Eigen::Vector3i step;
  Eigen::Vector3d next_t;   // ray parameter of the next boundary crossing per axis
  Eigen::Vector3d delta_t;  // ray parameter between crossings per axis
  for (int a = 0; a < 3; ++a) {
    if (direction[a] > 0) {
      step[a] = 1;
      next_t[a] = (min_corner_m_[a] + (cell[a] + 1) * resolution_m_ - from_m[a]) / direction[a];
      delta_t[a] = resolution_m_ / direction[a];
    } else if (direction[a] < 0) {
      step[a] = -1;
      next_t[a] = (min_corner_m_[a] + cell[a] * resolution_m_ - from_m[a]) / direction[a];
      delta_t[a] = -resolution_m_ / direction[a];
    } else {
      step[a] = 0;
      next_t[a] = delta_t[a] = std::numeric_limits<double>::infinity();
    }
  }
  // The walk visits at most the Manhattan distance in cells, plus one.
  const int max_steps = (target - cell).cwiseAbs().sum() + 1;
  for (int i = 0; i < max_steps && cell != target; ++i) {
    if (At(cell) == VoxelState::kOccupied) return true;
    int axis = 0;
    if (next_t[1] < next_t[axis]) axis = 1;
    if (next_t[2] < next_t[axis]) axis = 2;
    if (next_t[axis] > 1.0) break;
    cell[axis] += step[axis];
    next_t[axis] += delta_t[axis];
  }
  return false;
}

int64_t OccupancyGrid::Count(VoxelState state) const {
  return std::count(cells_.begin(), cells_.end(), state);
}

struct OccupancyMap::Tree {
  explicit Tree(double resolution_m) : octree(resolution_m) {}
  octomap::OcTree octree;
};

absl::StatusOr<std::unique_ptr<OccupancyMap>> OccupancyMap::Create(
    const OccupancyOptions& options, const geometry::StereoCameraModel& camera) {
  if (absl::Status status = ValidateOccupancyOptions(options); !status.ok()) return status;
  if (camera.width_px <= 0 || camera.height_px <= 0 || !(camera.fx_px > 0) || !(camera.fy_px > 0)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "occupancy map camera must have a positive size and focal length, got %dx%d px, f %g/%g px",
        camera.width_px, camera.height_px, camera.fx_px, camera.fy_px));
  }
  return std::unique_ptr<OccupancyMap>(new OccupancyMap(options, camera));
}

OccupancyMap::OccupancyMap(const OccupancyOptions& options, const geometry::StereoCameraModel& camera)
    : options_(options), camera_(camera), tree_(std::make_unique<Tree>(options.resolution_m)) {}

OccupancyMap::~OccupancyMap() = default;

absl::Status OccupancyMap::InsertDepth(const cv::Mat& depth_m, const Eigen::Isometry3d& T_world_camera) {
  if (depth_m.type() != CV_32FC1 || depth_m.cols != camera_.width_px || depth_m.rows != camera_.height_px) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "occupancy depth map must be CV_32FC1 of %dx%d px, got type %d of %dx%d px", camera_.width_px,
        camera_.height_px, depth_m.type(), depth_m.cols, depth_m.rows));
  }
  if (!T_world_camera.matrix().allFinite()) {
    return absl::InvalidArgumentError("occupancy depth map pose must be finite");
  }
  octomap::Pointcloud rays;
  const int step = options_.pixel_step;
  for (int v = step / 2; v < depth_m.rows; v += step) {
    const float* row = depth_m.ptr<float>(v);
    for (int u = step / 2; u < depth_m.cols; u += step) {
      const float z = row[u];
      if (!std::isfinite(z) || z < 0.0f) {
        return absl::InvalidArgumentError(
            absl::StrFormat("occupancy depth map has depth %g at pixel (%d, %d); depths must be >= 0 and finite",
                            z, u, v));
      }
      if (z == 0.0f) continue;
      const Eigen::Vector3d p_camera((u - camera_.cx_px) / camera_.fx_px * z,
                                     (v - camera_.cy_px) / camera_.fy_px * z, z);
      const Eigen::Vector3d p_world = T_world_camera * p_camera;
      rays.push_back(static_cast<float>(p_world.x()), static_cast<float>(p_world.y()),
                     static_cast<float>(p_world.z()));
    }
  }
  if (rays.size() == 0) return absl::OkStatus();
  const Eigen::Vector3d origin = T_world_camera.translation();
  tree_->octree.insertPointCloud(rays, octomap::point3d(origin.x(), origin.y(), origin.z()),
                                 options_.max_range_m, /*lazy_eval=*/false, /*discretize=*/true);
  ++inserted_frames_;
  return absl::OkStatus();
}

OccupancyGrid OccupancyMap::Snapshot(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m) const {
  const double r = options_.resolution_m;
  // OctoMap's voxel boundaries lie on multiples of the resolution.
  const Eigen::Vector3d min_corner = (min_m / r).array().floor().matrix() * r;
  const Eigen::Vector3i size = ((max_m - min_corner) / r).array().ceil().cast<int>().max(0);
  OccupancyGrid grid(min_corner, size, r);
  const Eigen::Vector3d max_corner = min_corner + size.cast<double>() * r;
  const octomap::OcTree& octree = tree_->octree;
  const octomap::point3d bbx_min(min_corner.x(), min_corner.y(), min_corner.z());
  const octomap::point3d bbx_max(max_corner.x() - 0.5 * r, max_corner.y() - 0.5 * r, max_corner.z() - 0.5 * r);
  for (auto it = octree.begin_leafs_bbx(bbx_min, bbx_max), end = octree.end_leafs_bbx(); it != end; ++it) {
    const VoxelState state = octree.isNodeOccupied(*it) ? VoxelState::kOccupied : VoxelState::kFree;
    const double half = 0.5 * it.getSize();
    const octomap::point3d c = it.getCoordinate();
    const Eigen::Vector3i lo = grid.IndexOf(Eigen::Vector3d(c.x() - half + 0.5 * r, c.y() - half + 0.5 * r,
                                                            c.z() - half + 0.5 * r));
    const int cells = std::max(1, static_cast<int>(std::lround(it.getSize() / r)));
    for (int k = 0; k < cells; ++k) {
      for (int j = 0; j < cells; ++j) {
        for (int i = 0; i < cells; ++i) grid.Set(lo + Eigen::Vector3i(i, j, k), state);
      }
    }
  }
  return grid;
}

int64_t OccupancyMap::leaf_count() const { return static_cast<int64_t>(tree_->octree.getNumLeafNodes()); }

}  // namespace uavrecon::occupancy
