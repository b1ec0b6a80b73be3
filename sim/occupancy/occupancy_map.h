// Observed and unknown space around the object (issue 19): an OctoMap occupancy octree
// (Hornung et al., "OctoMap: an efficient probabilistic 3D mapping framework based on
// octrees", Autonomous Robots 2013) fed with the dense model's keyframe depth maps at SLAM's
// poses. Every depth pixel used is a ray from the camera centre: the voxels it crosses become
// more likely free, the voxel it ends in more likely occupied (log-odds, clamped). Voxels no ray
// has reached stay unknown: that is what the TSDF cannot say (it holds only the band around
// the surface) and what the coverage planner needs (frontier.h, view_gain.h).
//
// The planner queries a flat copy of a box of the map (OccupancyGrid): ray marching through a
// flat array is one load per voxel, against the octree's descent of up to 16 levels.
//
// Knows nothing of the world or ground truth. Not thread-safe; deterministic (the map depends
// only on the calls and their order).
#ifndef UAVRECON_SIM_OCCUPANCY_OCCUPANCY_MAP_H_
#define UAVRECON_SIM_OCCUPANCY_OCCUPANCY_MAP_H_

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "sim/geometry/stereo_camera_model.h"

namespace uavrecon::occupancy {

struct OccupancyOptions {
  double resolution_m = 0.1;  // voxel edge
  // Rays are cut here (free up to the cut, no occupied end): stereo depth beyond it is too
  // uncertain to mark a voxel occupied (0.46 m per pixel of disparity at 4.4 m).
  double max_range_m = 4.4;
  // Every pixel_step-th pixel in both directions becomes a ray (8: 80 x 60 rays at 640 x 480).
  int pixel_step = 8;
};

// OK, or INVALID_ARGUMENT naming the first option out of its range.
absl::Status ValidateOccupancyOptions(const OccupancyOptions& options);

enum class VoxelState : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

// A box of voxels copied from the map: voxel (i, j, k) spans
// [min_corner + (i, j, k) * resolution, min_corner + (i + 1, j + 1, k + 1) * resolution).
// Outside the box every voxel reads kUnknown. A value type; thread-compatible.
class OccupancyGrid {
 public:
  // All voxels unknown. Requires size >= 0 componentwise and resolution_m > 0.
  OccupancyGrid(const Eigen::Vector3d& min_corner_m, const Eigen::Vector3i& size, double resolution_m);

  const Eigen::Vector3i& size() const { return size_; }
  double resolution_m() const { return resolution_m_; }
  const Eigen::Vector3d& min_corner_m() const { return min_corner_m_; }

  bool Contains(const Eigen::Vector3i& index) const {
    return (index.array() >= 0).all() && (index.array() < size_.array()).all();
  }
  VoxelState At(const Eigen::Vector3i& index) const {
    return Contains(index) ? cells_[Offset(index)] : VoxelState::kUnknown;
  }
  void Set(const Eigen::Vector3i& index, VoxelState state);  // ignored outside the box
  Eigen::Vector3i IndexOf(const Eigen::Vector3d& point_m) const;
  Eigen::Vector3d Centre_m(const Eigen::Vector3i& index) const;

  // True when a voxel on the segment from `from_m` to `to_m` is occupied, not counting the
  // voxel that holds `to_m` (the target may itself be surface). Voxels are walked exactly
  // (Amanatides and Woo, "A fast voxel traversal algorithm for ray tracing", Eurographics 1987).
  bool Blocked(const Eigen::Vector3d& from_m, const Eigen::Vector3d& to_m) const;

  int64_t Count(VoxelState state) const;

 private:
  size_t Offset(const Eigen::Vector3i& index) const {
    return (static_cast<size_t>(index.z()) * size_.y() + index.y()) * size_.x() + index.x();
  }

  Eigen::Vector3d min_corner_m_;
  Eigen::Vector3i size_;
  double resolution_m_;
  std::vector<VoxelState> cells_;
};

class OccupancyMap {
 public:
  // INVALID_ARGUMENT for invalid options or a camera without a positive size and focal length.
  static absl::StatusOr<std::unique_ptr<OccupancyMap>> Create(const OccupancyOptions& options,
                                                              const geometry::StereoCameraModel& camera);
  ~OccupancyMap();
  OccupancyMap(const OccupancyMap&) = delete;
  OccupancyMap& operator=(const OccupancyMap&) = delete;

  // Casts the rays of `depth_m` (CV_32FC1 of the camera's size, metres along the optical axis,
  // 0 where there is none) seen by the left camera at `T_world_camera`. INVALID_ARGUMENT, and
  // the map unchanged, for another image type or size, a non-finite pose or a negative or
  // non-finite depth. A map without any depth is OK and changes nothing.
  absl::Status InsertDepth(const cv::Mat& depth_m, const Eigen::Isometry3d& T_world_camera);

  // The voxels of the axis-aligned box [min_m, max_m] (grown to whole voxels of the octree's
  // grid), free or occupied by the octree's threshold (probability 0.5), unknown where no ray
  // reached. Requires min_m <= max_m.
  OccupancyGrid Snapshot(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m) const;

  int64_t inserted_frames() const { return inserted_frames_; }
  // Leaves of the octree (after pruning), a measure of its memory.
  int64_t leaf_count() const;
  const OccupancyOptions& options() const { return options_; }

 private:
  struct Tree;
  OccupancyMap(const OccupancyOptions& options, const geometry::StereoCameraModel& camera);

  OccupancyOptions options_;
  geometry::StereoCameraModel camera_;
  std::unique_ptr<Tree> tree_;
  int64_t inserted_frames_ = 0;
};

}  // namespace uavrecon::occupancy

#endif  // UAVRECON_SIM_OCCUPANCY_OCCUPANCY_MAP_H_
