#include "sim/planner/nbv_pipeline.h"

#include <algorithm>
#include <map>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace uavrecon::planner {
namespace {

// NBV+ (e): a normal within 45 deg of +z marks a top surface.
const double kTopNormalMinZ = std::cos(std::numbers::pi / 4.0);

}  // namespace

CloudExtent MeasureCloudExtent(const std::vector<Eigen::Vector3f>& cloud_m) {
  CloudExtent extent;
  extent.points = static_cast<int64_t>(cloud_m.size());
  if (cloud_m.empty()) return extent;
  extent.max_z_m = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3f& p : cloud_m) {
    extent.max_radius_m = std::max(extent.max_radius_m, double{p.head<2>().norm()});
    extent.max_z_m = std::max(extent.max_z_m, double{p.z()});
  }
  return extent;
}

std::vector<Eigen::Vector3f> ObjectSurface(const std::vector<Eigen::Vector3f>& surface_m, double resolution_m) {
  // Points per voxel, then 26-connected components of the occupied voxels (breadth first, in
  // key order: deterministic).
  std::map<VoxelKey, int> points;
  for (const Eigen::Vector3f& p : surface_m) ++points[VoxelKeyOf(p, resolution_m)];
  std::map<VoxelKey, int> component_of;
  std::vector<int> component_points;
  for (const auto& [seed, unused] : points) {
    if (component_of.count(seed)) continue;
    const int id = static_cast<int>(component_points.size());
    component_points.push_back(0);
    std::vector<VoxelKey> frontier = {seed};
    component_of[seed] = id;
    while (!frontier.empty()) {
      const VoxelKey key = frontier.back();
      frontier.pop_back();
      component_points[id] += points[key];
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) {
            const VoxelKey next = {key[0] + dx, key[1] + dy, key[2] + dz};
            if (points.count(next) && !component_of.count(next)) {
              component_of[next] = id;
              frontier.push_back(next);
            }
          }
        }
      }
    }
  }
  const int largest = component_points.empty()
                          ? 0
                          : *std::max_element(component_points.begin(), component_points.end());
  std::vector<Eigen::Vector3f> object;
  object.reserve(surface_m.size());
  for (const Eigen::Vector3f& p : surface_m) {
    if (component_points[component_of[VoxelKeyOf(p, resolution_m)]] >= kMinObjectComponentShare * largest) {
      object.push_back(p);
    }
  }
  return object;
}

CloudExtent MeasureSurfaceExtent(const std::vector<Eigen::Vector3f>& cloud_m, double resolution_m,
                                 int min_support_points, double min_z_m) {
  const VoxelSupport support(cloud_m, resolution_m);
  std::vector<Eigen::Vector3f> surface;
  surface.reserve(cloud_m.size());
  for (const Eigen::Vector3f& p : cloud_m) {
    if (p.z() >= min_z_m && support.PointsAround(p) >= min_support_points) surface.push_back(p);
  }
  return MeasureCloudExtent(surface);
}

NbvPipelineResult PlanNextBestViews(std::span<const MapPoint> map,
                                    const NbvPipelineOptions& options,
                                    const std::map<VoxelKey, int>& visits) {
  NbvPipelineResult result;
  // Thesis 3.3: crop box, then octree at the voxel resolution.
  std::vector<Eigen::Vector3f> cloud = CropToPolarBox(map, options.crop);
  result.cropped = MeasureCloudExtent(cloud);
  if (cloud.empty()) return result;
  std::optional<VoxelSupport> support;
  std::optional<VoxelSupport> surface_nearby;  // NBV+ (f): the observed surface, by voxel
  // The top that NBV+ (e) covers: of the supported points only under (f).
  double top_z_m = result.cropped.max_z_m;
  if (options.min_support_points > 0) {
    support.emplace(cloud, options.voxel_resolution_m);
    top_z_m = -std::numeric_limits<double>::infinity();
    std::vector<Eigen::Vector3f> surface;
    for (const Eigen::Vector3f& p : cloud) {
      if (support->PointsAround(p) < options.min_support_points) continue;
      top_z_m = std::max(top_z_m, double{p.z()});
      if (p.z() >= options.surface_min_z_m) surface.push_back(p);
    }
    surface_nearby.emplace(ObjectSurface(surface, options.voxel_resolution_m), options.voxel_resolution_m);
  }
  const DensityOctree octree(std::move(cloud), options.voxel_resolution_m);
  // Thesis Algorithm 2: centroids of low-density voxels (eq. 3.4), sorted by key.
  for (const DensityVoxel& voxel : octree.LowDensityVoxels(options.nop_threshold)) {
    if (options.max_visits_per_voxel > 0) {
      const auto it = visits.find(voxel.key);
      if (it != visits.end() && it->second >= options.max_visits_per_voxel) continue;
    }
    // NBV+ (f): a sparse voxel with sparse surroundings is SLAM noise, not thin surface.
    if (support && support->PointsAround(voxel.key) < options.min_support_points) {
      ++result.unsupported_voxels;
      continue;
    }
    if (surface_nearby && surface_nearby->PointsAround(voxel.key) == 0) {
      ++result.off_surface_voxels;
      continue;
    }
    // Thesis 3.4: the local surface normal from neighbouring map points.
    const std::vector<Eigen::Vector3f> neighbours =
        octree.NearestPoints(voxel.centroid_m, options.normal_neighbours);
    const Eigen::Vector3d horizontal(voxel.centroid_m.x(), voxel.centroid_m.y(), 0.0);
    const Eigen::Vector3d radial =
        horizontal.norm() > 1e-9 ? horizontal.normalized() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d normal =
        EstimateSurfaceNormal(neighbours, voxel.centroid_m).value_or(radial);
    NbvCandidate candidate;
    candidate.key = voxel.key;
    candidate.voxel_centroid_m = voxel.centroid_m;
    candidate.voxel_points = voxel.points;
    const bool near_top = voxel.centroid_m.z() >= top_z_m - options.voxel_resolution_m;
    if (options.cover_top && near_top && normal.z() >= kTopNormalMinZ) {
      candidate.top_view = true;
      candidate.view = PositionTopView(voxel.centroid_m, options.placement.polar_radius_m,
                                       options.top_pitch_rad, options.fallback_theta_rad);
      // A side view cannot see an upward surface either: out of range means no NBV.
      if (options.top_view_max_distance_m > 0 &&
          (candidate.view.position_m - voxel.centroid_m).norm() > options.top_view_max_distance_m) {
        ++result.top_voxels_out_of_range;
        continue;
      }
    } else {
      // Thesis Algorithm 3 and 4.2.
      candidate.view = PositionNbvOnCylinder(voxel.centroid_m, normal, options.placement);
    }
    result.nbvs.push_back(candidate);
  }
  return result;
}

}  // namespace uavrecon::planner
