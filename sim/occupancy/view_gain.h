// Which frontier voxels a candidate view would see (issue 19): the visibility half of the
// information gain of Bircher et al. (ICRA 2016, section IV-B: unmapped volume in the sensor
// frustum) and Isler et al. (ICRA 2016, section III-A: occlusion-aware, rays stop at occupied
// voxels), limited to where stereo depth is trustworthy.
#ifndef UAVRECON_SIM_OCCUPANCY_VIEW_GAIN_H_
#define UAVRECON_SIM_OCCUPANCY_VIEW_GAIN_H_

#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "sim/geometry/stereo_camera_model.h"
#include "sim/occupancy/frontier.h"
#include "sim/occupancy/occupancy_map.h"

namespace uavrecon::occupancy {

struct ViewGainOptions {
  double min_range_m = 0.5;  // the dense model's depth range (DenseSpec min/max_depth_m)
  double max_range_m = 4.0;
  // A voxel seen at more than this angle between the line of sight and its free direction is
  // not counted (stereo matching fails at grazing incidence).
  double max_incidence_rad = 1.2217;  // 70 deg
  // Pixels of the image border not counted (block matching has no depth there).
  double image_margin_px = 16.0;
};

// Indices into `frontier` of the voxels the left camera at `T_world_camera` sees: within the
// range (distance from the camera), inside the image less the margin, at most the incidence
// angle, and with no occupied voxel of `grid` between the camera and the voxel. Ascending.
// Thread-safe (pure).
std::vector<int> VisibleFrontier(const OccupancyGrid& grid, std::span<const FrontierVoxel> frontier,
                                 const geometry::StereoCameraModel& camera,
                                 const Eigen::Isometry3d& T_world_camera, const ViewGainOptions& options);

// The share of the image, in cells of `cell_px` pixels, onto which an occupied voxel of
// `occupied_m` (voxel centres, edge `resolution_m`) within `close_range_m` of the camera
// projects: how much of the view stereo SLAM would find close structure in (its close
// points, ORB-SLAM2's 40 baselines). Occlusion is ignored (a nearer surface only hides a
// farther close one). In [0, 1]. Thread-safe (pure).
double CloseStructureShare(std::span<const Eigen::Vector3d> occupied_m, double resolution_m,
                           const geometry::StereoCameraModel& camera, const Eigen::Isometry3d& T_world_camera,
                           double close_range_m, int cell_px = 20);

// The centres of the occupied voxels of `grid`, in grid order.
std::vector<Eigen::Vector3d> OccupiedCentres(const OccupancyGrid& grid);

}  // namespace uavrecon::occupancy

#endif  // UAVRECON_SIM_OCCUPANCY_VIEW_GAIN_H_
