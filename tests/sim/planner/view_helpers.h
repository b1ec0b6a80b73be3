// Views the planner tests build by hand: on a cylinder about the z axis, facing it.
#ifndef UAVRECON_TESTS_SIM_PLANNER_VIEW_HELPERS_H_
#define UAVRECON_TESTS_SIM_PLANNER_VIEW_HELPERS_H_

#include <cmath>
#include <utility>
#include <vector>

#include "sim/geometry/pose.h"
#include "sim/planner/coverage_views.h"

namespace uavrecon::planner::test_views {

// At `radius_m` and bearing `theta_rad`, height `z_m`, yawed to the axis, pitched `pitch_rad`.
inline CoverageView ViewOn(double radius_m, double theta_rad, double z_m, double pitch_rad = 0.0,
                           bool on_ring = false, std::vector<int> visible = {}) {
  CoverageView view;
  view.view.position_m = Eigen::Vector3d(radius_m * std::cos(theta_rad), radius_m * std::sin(theta_rad), z_m);
  view.view.yaw_rad = geometry::YawFacingAxis(view.view.position_m);
  view.view.pitch_rad = pitch_rad;
  view.on_ring = on_ring;
  view.visible = std::move(visible);
  return view;
}

}  // namespace uavrecon::planner::test_views

#endif  // UAVRECON_TESTS_SIM_PLANNER_VIEW_HELPERS_H_
