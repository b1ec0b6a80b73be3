// The safety rules the mission applies to what an external planner asks for (issue 21,
// docs/planner-api.md "Safety rules"): the flight envelope of planner.external, and the
// standoff from the planner's map, checked along the straight leg flown to each view. The
// helix primitive flies on the polar cylinder, which the spec's rules keep clear of the
// object (sim/spec validate.cc, CheckEnclosure), so only its heights are checked.
//
// Pure functions over values; thread-safe.
#ifndef UAVRECON_SIM_PLANNER_EXTERNAL_SAFETY_H_
#define UAVRECON_SIM_PLANNER_EXTERNAL_SAFETY_H_

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/planner/map_point.h"
#include "uavrecon/v1/mission.pb.h"
#include "uavrecon/v1/planner.pb.h"

namespace uavrecon::planner {

// The map points a leg is checked against: those of `map` inside the planner's crop box (the
// object's region: what the built-in planners plan on; the ground below crop_box.min_z_m is
// kept away by the envelope's min_z_m instead) and, for a sparse map, observed by at least
// planner.external.min_observations keyframes (SLAM's unconfirmed points do not block).
std::vector<Eigen::Vector3d> StandoffPoints(std::span<const MapPoint> map,
                                            const uavrecon::v1::PlannerSpec& spec);

// Why the straight leg from `from_m` to `view` may not be flown, or nullopt when it may. The
// reasons name the rule and the values: a non-finite field, a yaw outside [-1e6, 1e6] deg, a
// pitch outside [-45, 45] deg, a dwell outside [0, max_dwell_s],
// a height outside [min_z_m, max_z_m], a horizontal distance from the axis above
// max_horizontal_distance_m, or a leg passing closer than min_standoff_m to a point of
// `standoff_points` (the closest one is named).
std::optional<std::string> RefuseView(const Eigen::Vector3d& from_m,
                                      const uavrecon::v1::PlannerView& view,
                                      std::span<const Eigen::Vector3d> standoff_points,
                                      const uavrecon::v1::ExternalPlannerSpec& rules);

// Distance from `point_m` to the segment [a_m, b_m].
double DistanceToSegment_m(const Eigen::Vector3d& point_m, const Eigen::Vector3d& a_m,
                           const Eigen::Vector3d& b_m);

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_EXTERNAL_SAFETY_H_
