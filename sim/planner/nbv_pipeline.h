// One NBV planning pass over the map (thesis 3.3-3.4, Algorithms 2 and 3): crop box, octree,
// low-density voxel centroids, surface normals, NBVs on the polar cylinder; plus NBV+'s
// per-voxel visit limit (a), top views (e) and the outlier rule (f).
#ifndef UAVRECON_SIM_PLANNER_NBV_PIPELINE_H_
#define UAVRECON_SIM_PLANNER_NBV_PIPELINE_H_

#include <cstdint>
#include <map>
#include <span>
#include <vector>

#include "sim/planner/map_point.h"
#include "sim/planner/nbv_positioning.h"
#include "sim/planner/voxel_density.h"

namespace uavrecon::planner {

struct NbvPipelineOptions {
  PolarCropBox crop;
  double voxel_resolution_m = 0.4;
  int nop_threshold = 5;
  int normal_neighbours = 20;
  NbvPlacement placement;
  // NBV+ (a): voxels visited this many times give no more NBVs; 0 disables (the thesis).
  int max_visits_per_voxel = 0;
  // NBV+ (e): low-density voxels with an upward normal (within 45 deg of +z) within one voxel
  // of the cloud's top become views from above at top_pitch_rad (> 0).
  bool cover_top = false;
  double top_pitch_rad = 0.0;
  // ... and a top voxel whose top view would be farther than this from it (along the optical
  // axis) gets no NBV at all; 0 = no limit.
  double top_view_max_distance_m = 0.0;
  double fallback_theta_rad = 0.0;  // bearing for a top centroid on the axis (the vehicle's)
  // NBV+ (f): low-density voxels whose 3x3x3 neighbourhood holds fewer points are outliers and
  // give no NBV (VoxelSupport); 0 disables (the thesis).
  int min_support_points = 0;
  // NBV+ (f), issue 18: ... and so are low-density voxels with no object surface within one
  // voxel: no supported point at or above this height, in a piece of the surface connected to
  // the object's (ObjectSurface), in their 3x3x3 neighbourhood. A cluster of ground noise or
  // stereo mismatches metres from the object can support itself; it is not next to the
  // object. Applies with min_support_points > 0.
  double surface_min_z_m = 0.25;
};

struct NbvCandidate {
  VoxelKey key{};
  Eigen::Vector3d voxel_centroid_m = Eigen::Vector3d::Zero();
  int voxel_points = 0;
  ViewPose view;
  bool top_view = false;
};

// Horizontal and vertical extent of a cloud (NBV+ (d)).
struct CloudExtent {
  int64_t points = 0;
  double max_radius_m = 0.0;  // largest distance from the z axis
  double max_z_m = 0.0;       // top of the observed points
};

struct NbvPipelineResult {
  std::vector<NbvCandidate> nbvs;  // sorted by voxel key
  CloudExtent cropped;             // of the points after the crop box
  int unsupported_voxels = 0;      // low-density voxels dropped by NBV+ (f)
  int top_voxels_out_of_range = 0;  // dropped by NBV+ (e)'s top_view_max_distance_m
  int off_surface_voxels = 0;       // dropped by NBV+ (f): no observed surface next to them
};

// Runs the pass. `visits` counts the visits per voxel (NBV+ (a); ignored when
// max_visits_per_voxel is 0). Deterministic; thread-safe (pure).
NbvPipelineResult PlanNextBestViews(std::span<const MapPoint> map,
                                    const NbvPipelineOptions& options,
                                    const std::map<VoxelKey, int>& visits);

CloudExtent MeasureCloudExtent(const std::vector<Eigen::Vector3f>& cloud_m);

// Issue 18: the object's part of an observed surface. The surface's occupied voxels of
// `resolution_m` split into 26-connected pieces; the pieces holding at least
// kMinObjectComponentShare of the largest one's points are the object, the rest (a dense
// cluster of wrong stereo points by the take-off spot, 0.4-0.6 m above the ground, measured on
// the 2 x 2 x 4 m cuboid) is not. Returns the object's points in input order.
inline constexpr double kMinObjectComponentShare = 0.1;
std::vector<Eigen::Vector3f> ObjectSurface(const std::vector<Eigen::Vector3f>& surface_m, double resolution_m);

// NBV+ (d) with (f): the extent of the observed surface. Counts only points at or above
// `min_z_m` (ground noise near z = 0 cannot be told from the object's base) whose voxel of
// `resolution_m` has at least `min_support_points` points around it (0: every point).
// `points` is the number of points counted.
CloudExtent MeasureSurfaceExtent(const std::vector<Eigen::Vector3f>& cloud_m, double resolution_m,
                                 int min_support_points, double min_z_m);

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_NBV_PIPELINE_H_
