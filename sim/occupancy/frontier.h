// Surface frontier voxels (issue 19): unknown voxels next to observed surface, on the side of
// observed free space: where the surface the planner has mapped continues out of sight. This is
// the "frontier" of Yamauchi (1997) restricted to the object's surface, as in the rear-side and
// proximity-count gains of Isler et al. (ICRA 2016, section III) and Delmerico et al. (2018): an
// unknown voxel deep in unobserved space is no evidence of surface, and one inside the object
// (behind the observed surface, with no free neighbour) can never be seen.
#ifndef UAVRECON_SIM_OCCUPANCY_FRONTIER_H_
#define UAVRECON_SIM_OCCUPANCY_FRONTIER_H_

#include <vector>

#include <Eigen/Core>

#include "sim/occupancy/occupancy_map.h"

namespace uavrecon::occupancy {

struct FrontierVoxel {
  Eigen::Vector3i index = Eigen::Vector3i::Zero();  // in the grid it was found in
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  // Unit vector towards the observed free space next to it (the mean of the directions to its
  // free face neighbours): the side it can be seen from.
  Eigen::Vector3d free_direction = Eigen::Vector3d::UnitZ();
};

// The part of space searched: a z-axis cylinder (the planner's crop region, thesis 3.3) between
// two heights. min_z_m keeps the ground plane out (its underside is unknown forever).
struct FrontierRegion {
  double radius_m = 1e9;
  double min_z_m = -1e9;
  double max_z_m = 1e9;
};

// The voxels of `grid` inside `region` that are unknown, have at least one free face
// neighbour and at least one occupied voxel among their 26 neighbours. In grid order (x
// fastest), so the result is deterministic. Thread-safe (pure).
std::vector<FrontierVoxel> FindSurfaceFrontier(const OccupancyGrid& grid, const FrontierRegion& region);

}  // namespace uavrecon::occupancy

#endif  // UAVRECON_SIM_OCCUPANCY_FRONTIER_H_
