// The first and last legs every strategy flies, and when a flown phase is over (thesis Algorithm 1): the take-off U_INIT from
// the start pose onto the polar cylinder, and the return U_REST from the cylinder to the start.
// Shared by CoveragePlanner and KnownModelPlanner. Pure functions; thread-safe.
#ifndef UAVRECON_SIM_PLANNER_TAKEOFF_RETURN_H_
#define UAVRECON_SIM_PLANNER_TAKEOFF_RETURN_H_

#include <vector>

#include <Eigen/Core>

#include "sim/geometry/setpoint.h"
#include "sim/planner/polar_trajectory.h"

namespace uavrecon::planner {

// At rest at `position_m` facing `yaw_rad` (wrapped): where a planner holds before its first path.
geometry::PoseSetpoint RestAt(const Eigen::Vector3d& position_m, double yaw_rad);

// Whether the phase flying `trajectory` is over at `sim_time_s`: its last path has ended and the
// vehicle (at `vehicle_position_m`, SLAM's estimate) is within kArrivalTolerance_m of its end,
// or kArrivalTimeout_s have passed since (planner_spec.h).
bool TrajectoryFlown(const Trajectory& trajectory, double sim_time_s, const Eigen::Vector3d& vehicle_position_m);

// Bearing of a position about the z axis; `fallback_rad` on the axis.
double BearingAbout(const Eigen::Vector3d& position_m, double fallback_rad);

// U_INIT: from the start pose (at rest, pitch 0) lift to max(start z, initial_height_m) (eq. 3.3)
// while turning to face the axis and pitching to `pitch_rad`, then straight onto the polar
// cylinder of `radius_m` at the start's bearing (skipped when the start is on it).
LinePath TakeOffPath(const Eigen::Vector3d& start_position_m, double start_yaw_rad, double initial_height_m,
                     double radius_m, double pitch_rad, const MotionLimits& limits);

// U_REST from `from` (at rest on the polar cylinder of `radius_m`): along the cylinder the
// shorter way (Algorithm 4) to the start's bearing at the lift height, pitch levelling, then
// straight in to above the start and down to it. One or two paths, to append in order.
std::vector<Trajectory::Path> ReturnPaths(const geometry::PoseSetpoint& from, const Eigen::Vector3d& start_position_m,
                                          double start_yaw_rad, double initial_height_m, double radius_m,
                                          const MotionLimits& limits);

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_TAKEOFF_RETURN_H_
