#include "sim/planner/voxel_density.h"

#include <pcl/octree/octree_search.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>

#include "base/check.h"

namespace uavrecon::planner {

std::vector<Eigen::Vector3f> CropToPolarBox(std::span<const MapPoint> map,
                                            const PolarCropBox& box) {
  // Thesis 3.3: the crop box removes outliers (far points, ground) before voxelisation.
  std::vector<Eigen::Vector3f> cropped;
  cropped.reserve(map.size());
  const double max_radius_sq = box.max_radius_m * box.max_radius_m;
  for (const MapPoint& point : map) {
    const Eigen::Vector3f& p = point.position_m;
    const double radius_sq = double{p.x()} * p.x() + double{p.y()} * p.y();
    if (radius_sq < max_radius_sq && p.z() >= box.min_z_m && p.z() <= box.max_z_m &&
        p.allFinite()) {
      cropped.push_back(p);
    }
  }
  return cropped;
}

VoxelKey VoxelKeyOf(const Eigen::Vector3f& p, double resolution_m) {
  VoxelKey key{};
  for (int axis = 0; axis < 3; ++axis) {
    key[axis] = static_cast<int>(std::floor(double{p[axis]} / resolution_m));
  }
  return key;
}

VoxelSupport::VoxelSupport(const std::vector<Eigen::Vector3f>& cloud_m, double resolution_m)
    : resolution_m_(resolution_m) {
  UAVRECON_CHECK(resolution_m > 0);
  for (const Eigen::Vector3f& p : cloud_m) ++points_per_voxel_[VoxelKeyOf(p, resolution_m)];
  // Queries are nearly always for occupied voxels (a point's, a low-density voxel's).
  for (const auto& [key, count] : points_per_voxel_) points_around_.emplace(key, SumAround(key));
}

int VoxelSupport::PointsAround(const VoxelKey& key) const {
  const auto it = points_around_.find(key);
  return it != points_around_.end() ? it->second : SumAround(key);
}

int VoxelSupport::SumAround(const VoxelKey& key) const {
  int points = 0;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = points_per_voxel_.find({key[0] + dx, key[1] + dy, key[2] + dz});
        if (it != points_per_voxel_.end()) points += it->second;
      }
    }
  }
  return points;
}

struct DensityOctree::Impl {
  explicit Impl(double resolution_m)
      : cloud(new pcl::PointCloud<pcl::PointXYZ>), octree(resolution_m) {}
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;
  // Leaves hold point indices: getSize() is the thesis's NoP, and the tree answers k-NN.
  mutable pcl::octree::OctreePointCloudSearch<pcl::PointXYZ> octree;
  Eigen::Vector3d grid_origin_m = Eigen::Vector3d::Zero();
};

DensityOctree::DensityOctree(std::vector<Eigen::Vector3f> cloud_m, double resolution_m)
    : cloud_m_(std::move(cloud_m)),
      resolution_m_(resolution_m),
      impl_(std::make_unique<Impl>(resolution_m)) {
  UAVRECON_CHECK(resolution_m > 0);
  if (cloud_m_.empty()) return;
  impl_->cloud->reserve(cloud_m_.size());
  Eigen::Vector3f lo = cloud_m_.front();
  Eigen::Vector3f hi = cloud_m_.front();
  for (const Eigen::Vector3f& p : cloud_m_) {
    impl_->cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // PCL centres a bounding box that is not a power-of-two cube of leaves, which would shift
  // the grid with the cloud. A cube whose corner is a multiple of the resolution and whose side
  // is resolution * 2^depth is kept as given, so leaf bounds are world-aligned VoxelKey boxes.
  Eigen::Vector3d origin;
  long cells = 2;
  for (int axis = 0; axis < 3; ++axis) {
    origin[axis] = std::floor(lo[axis] / resolution_m) * resolution_m;
    cells =
        std::max(cells, static_cast<long>(std::ceil((hi[axis] - origin[axis]) / resolution_m)) + 1);
  }
  long side_cells = 1;
  while (side_cells < cells) side_cells *= 2;
  const double side_m = static_cast<double>(side_cells) * resolution_m;
  impl_->grid_origin_m = origin;
  impl_->octree.defineBoundingBox(origin.x(), origin.y(), origin.z(), origin.x() + side_m,
                                  origin.y() + side_m, origin.z() + side_m);
  impl_->octree.setInputCloud(impl_->cloud);
  impl_->octree.addPointsFromInputCloud();
}

DensityOctree::~DensityOctree() = default;

std::vector<DensityVoxel> DensityOctree::OccupiedVoxels() const {
  std::vector<DensityVoxel> voxels;
  if (cloud_m_.empty()) return voxels;
  auto& octree = impl_->octree;
  for (auto it = octree.leaf_depth_begin(); it != octree.leaf_depth_end(); ++it) {
    Eigen::Vector3f min_m;
    Eigen::Vector3f max_m;
    octree.getVoxelBounds(it, min_m, max_m);
    DensityVoxel voxel;
    // Thesis eq. 3.4: the centroid is the middle of the voxel's bounds.
    voxel.centroid_m = 0.5 * (min_m.cast<double>() + max_m.cast<double>());
    for (int axis = 0; axis < 3; ++axis) {
      voxel.key[axis] = static_cast<int>(std::floor(voxel.centroid_m[axis] / resolution_m_));
    }
    voxel.points = static_cast<int>(it.getLeafContainer().getSize());
    voxels.push_back(voxel);
  }
  std::sort(voxels.begin(), voxels.end(),
            [](const DensityVoxel& a, const DensityVoxel& b) { return a.key < b.key; });
  return voxels;
}

std::vector<DensityVoxel> DensityOctree::LowDensityVoxels(int nop_threshold) const {
  // Thesis Algorithm 2: keep the leaves whose number of points is below V_th.
  std::vector<DensityVoxel> voxels = OccupiedVoxels();
  std::erase_if(voxels,
                [nop_threshold](const DensityVoxel& v) { return v.points >= nop_threshold; });
  return voxels;
}

std::vector<Eigen::Vector3f> DensityOctree::NearestPoints(const Eigen::Vector3d& query_m,
                                                          int k) const {
  std::vector<Eigen::Vector3f> nearest;
  if (cloud_m_.empty() || k <= 0) return nearest;
  pcl::Indices indices;
  std::vector<float> distances_sq;
  const pcl::PointXYZ query(static_cast<float>(query_m.x()), static_cast<float>(query_m.y()),
                            static_cast<float>(query_m.z()));
  impl_->octree.nearestKSearch(query, std::min<int>(k, static_cast<int>(cloud_m_.size())), indices,
                               distances_sq);
  nearest.reserve(indices.size());
  for (const auto index : indices) nearest.push_back(cloud_m_[index]);
  return nearest;
}

}  // namespace uavrecon::planner
