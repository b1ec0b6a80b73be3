// Point cloud processing of the thesis (3.3, Algorithm 2): crop-box filter of the map, octree
// voxelisation and the centroids of low-density voxels (equation 3.4). PCL stays in the .cc.
#ifndef UAVRECON_SIM_PLANNER_VOXEL_DENSITY_H_
#define UAVRECON_SIM_PLANNER_VOXEL_DENSITY_H_

#include <Eigen/Core>
#include <array>
#include <map>
#include <memory>
#include <span>
#include <vector>

#include "sim/planner/map_point.h"

namespace uavrecon::planner {

// Thesis 3.3 crop box, as a cylinder: keeps points with horizontal radius < max_radius_m and
// min_z_m <= z <= max_z_m.
struct PolarCropBox {
  double max_radius_m = 3.5;  // polar radius minus the radial margin
  double min_z_m = 0.05;
  double max_z_m = 20.0;
};

// Returns the positions of the map points inside `box`, in map order. Thread-safe (pure).
std::vector<Eigen::Vector3f> CropToPolarBox(std::span<const MapPoint> map, const PolarCropBox& box);

// A voxel index in a world-aligned grid: voxel (i, j, k) spans
// [i, i+1) x [j, j+1) x [k, k+1) times the resolution. Stable across updates, so it can key
// per-voxel state (NBV+ visit counts). Ordered lexicographically (x, y, z).
using VoxelKey = std::array<int, 3>;

// The voxel holding `p` in the grid of `resolution_m` (floor of p / resolution_m per axis).
VoxelKey VoxelKeyOf(const Eigen::Vector3f& p, double resolution_m);

// Points per voxel of a cloud, for NBV+ (f): how many points lie in the 3x3x3 voxels around
// a voxel (its own included). An isolated cluster of SLAM outliers has a few; observed surface,
// even a thin patch of it, has the points of its neighbours on the same surface. Thread-safe
// (const after construction).
class VoxelSupport {
 public:
  // Requires resolution_m > 0.
  VoxelSupport(const std::vector<Eigen::Vector3f>& cloud_m, double resolution_m);
  int PointsAround(const VoxelKey& key) const;
  int PointsAround(const Eigen::Vector3f& p) const { return PointsAround(VoxelKeyOf(p, resolution_m_)); }

 private:
  int SumAround(const VoxelKey& key) const;
  double resolution_m_;
  std::map<VoxelKey, int> points_per_voxel_;
  std::map<VoxelKey, int> points_around_;  // SumAround of every occupied voxel, computed once
};

struct DensityVoxel {
  VoxelKey key{};
  Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();  // thesis eq. 3.4: mid of the bounds
  int points = 0;
};

// Octree over a cloud at a fixed leaf resolution, with the leaf grid aligned to multiples of
// the resolution in world coordinates (so leaf bounds are the VoxelKey boxes). Wraps PCL's
// point-index octree, which serves both the per-leaf counts (Algorithm 2) and the nearest
// neighbours used for normals (3.4). Not thread-safe for concurrent calls on one instance
// (PCL search keeps scratch state); build one per thread.
class DensityOctree {
 public:
  // Requires resolution_m > 0. An empty cloud gives an empty octree.
  DensityOctree(std::vector<Eigen::Vector3f> cloud_m, double resolution_m);
  ~DensityOctree();
  DensityOctree(const DensityOctree&) = delete;
  DensityOctree& operator=(const DensityOctree&) = delete;

  const std::vector<Eigen::Vector3f>& cloud() const { return cloud_m_; }
  double resolution_m() const { return resolution_m_; }

  // All occupied leaves with their point counts, sorted by key.
  std::vector<DensityVoxel> OccupiedVoxels() const;
  // Thesis Algorithm 2: occupied leaves holding fewer than `nop_threshold` points, sorted by key.
  std::vector<DensityVoxel> LowDensityVoxels(int nop_threshold) const;
  // Up to k cloud points nearest to `query_m`, nearest first (fewer if the cloud is smaller).
  std::vector<Eigen::Vector3f> NearestPoints(const Eigen::Vector3d& query_m, int k) const;

 private:
  struct Impl;
  std::vector<Eigen::Vector3f> cloud_m_;
  double resolution_m_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_VOXEL_DENSITY_H_
