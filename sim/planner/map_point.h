// The planner's view of the SLAM map: positions and observation counts, nothing else
// (docs/architecture.md, "Dependency direction": the planner never sees ground truth or the world).
#ifndef UAVRECON_SIM_PLANNER_MAP_POINT_H_
#define UAVRECON_SIM_PLANNER_MAP_POINT_H_

#include <Eigen/Core>

namespace uavrecon::planner {

struct MapPoint {
  Eigen::Vector3f position_m = Eigen::Vector3f::Zero();  // world frame (the map is anchored)
  int observations = 0;  // keyframes that observe the point (informational; every point counts)
};

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_MAP_POINT_H_
