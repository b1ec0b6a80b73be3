#include "sim/planner/takeoff_return.h"

#include <cmath>
#include <numbers>

#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"
#include "sim/planner/nbv_ordering.h"
#include "sim/planner/planner_spec.h"

namespace uavrecon::planner {
namespace {

// Appends `w` unless it repeats the previous waypoint (a zero leg would only add a stop).
void AddLineWaypoint(std::vector<LineWaypoint>& waypoints, const LineWaypoint& w) {
  if (!waypoints.empty()) {
    const LineWaypoint& last = waypoints.back();
    if ((last.position_m - w.position_m).norm() < 1e-6 &&
        std::abs(geometry::WrapToPi(last.yaw_rad - w.yaw_rad)) < 1e-9 &&
        std::abs(last.pitch_rad - w.pitch_rad) < 1e-9) {
      return;
    }
  }
  waypoints.push_back(w);
}

}  // namespace

geometry::PoseSetpoint RestAt(const Eigen::Vector3d& position_m, double yaw_rad) {
  geometry::PoseSetpoint hold;
  hold.position_m = position_m;
  hold.yaw_rad = geometry::WrapToPi(yaw_rad);
  return hold;
}

bool TrajectoryFlown(const Trajectory& trajectory, double sim_time_s, const Eigen::Vector3d& vehicle_position_m) {
  const double end_s = trajectory.end_time_s();
  if (sim_time_s < end_s) return false;
  const double miss_m = (vehicle_position_m - trajectory.EndSetpoint().position_m).norm();
  return miss_m <= kArrivalTolerance_m || sim_time_s >= end_s + kArrivalTimeout_s;
}

double BearingAbout(const Eigen::Vector3d& position_m, double fallback_rad) {
  return position_m.head<2>().norm() > 1e-9 ? std::atan2(position_m.y(), position_m.x()) : fallback_rad;
}

LinePath TakeOffPath(const Eigen::Vector3d& start_position_m, double start_yaw_rad, double initial_height_m,
                     double radius_m, double pitch_rad, const MotionLimits& limits) {
  const double bearing = BearingAbout(start_position_m, start_yaw_rad + std::numbers::pi);
  const double lift_z_m = std::max(start_position_m.z(), initial_height_m);
  const Eigen::Vector3d on_cylinder(radius_m * std::cos(bearing), radius_m * std::sin(bearing), lift_z_m);
  const double facing_yaw = geometry::YawFacingAxis(on_cylinder);
  std::vector<LineWaypoint> waypoints;
  AddLineWaypoint(waypoints, {start_position_m, start_yaw_rad, 0.0});
  AddLineWaypoint(waypoints, {Eigen::Vector3d(start_position_m.x(), start_position_m.y(), lift_z_m), facing_yaw, pitch_rad});
  AddLineWaypoint(waypoints, {on_cylinder, facing_yaw, pitch_rad});
  return LinePath::Through(waypoints, limits);
}

std::vector<Trajectory::Path> ReturnPaths(const geometry::PoseSetpoint& from, const Eigen::Vector3d& start_position_m,
                                          double start_yaw_rad, double initial_height_m, double radius_m,
                                          const MotionLimits& limits) {
  const double theta_from = BearingAbout(from.position_m, 0.0);
  const double theta_start = BearingAbout(start_position_m, start_yaw_rad + std::numbers::pi);
  const double lift_z_m = std::max(start_position_m.z(), initial_height_m);
  std::vector<Trajectory::Path> paths;
  CylinderPath along = CylinderPath::Through(
      radius_m,
      {{theta_from, from.position_m.z(), from.pitch_rad, 0.0},
       {theta_from + ShorterTurn_rad(theta_from, theta_start), lift_z_m, 0.0, 0.0}},
      limits);
  const geometry::PoseSetpoint on_cylinder = along.Evaluate(along.duration_s());
  paths.push_back(std::move(along));
  std::vector<LineWaypoint> waypoints;
  AddLineWaypoint(waypoints, {on_cylinder.position_m, on_cylinder.yaw_rad, 0.0});
  AddLineWaypoint(waypoints, {Eigen::Vector3d(start_position_m.x(), start_position_m.y(), lift_z_m), start_yaw_rad, 0.0});
  AddLineWaypoint(waypoints, {start_position_m, start_yaw_rad, 0.0});
  if (waypoints.size() > 1) paths.push_back(LinePath::Through(waypoints, limits));
  return paths;
}

}  // namespace uavrecon::planner
