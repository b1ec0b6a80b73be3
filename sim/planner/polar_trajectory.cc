#include "sim/planner/polar_trajectory.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "base/check.h"
#include "sim/geometry/angles.h"

namespace uavrecon::planner {
namespace {

// The slowest coordinate sets a leg's duration, never shorter than one blend window.
double LegDuration_s(std::initializer_list<double> times_s, double blend_time_s) {
  double duration_s = blend_time_s;
  for (const double t : times_s) duration_s = std::max(duration_s, t);
  return duration_s;
}

}  // namespace

CylinderPath::CylinderPath(double radius_m, BlendedPolyline<3> path,
                           std::vector<double> arrival_times_s, double time_offset_s)
    : radius_m_(radius_m),
      path_(std::move(path)),
      arrival_times_s_(std::move(arrival_times_s)),
      time_offset_s_(time_offset_s) {}

CylinderPath CylinderPath::StopFrom(double radius_m, const geometry::PoseSetpoint& from,
                                    const MotionLimits& limits) {
  UAVRECON_CHECK(radius_m > 0);
  const double blend_s = limits.blend_time_s;
  const Eigen::Vector2d p = from.position_m.head<2>();
  const double theta = std::atan2(p.y(), p.x());
  // Angular rate from the tangential velocity: (p x v)_z / r^2.
  const double theta_rate =
      (p.x() * from.velocity_m_s.y() - p.y() * from.velocity_m_s.x()) / p.squaredNorm();
  const Eigen::Vector3d q0(theta, from.position_m.z(), from.pitch_rad);
  const Eigen::Vector3d rate(theta_rate, from.velocity_m_s.z(), 0.0);
  // A one-leg polyline whose leg runs at `rate` and whose stop blend begins at local time
  // blend_s (= knot 1 - blend_s / 2): evaluated from there, it starts at q0 with `rate`.
  const Eigen::Vector3d end = q0 + 0.5 * blend_s * rate;
  BlendedPolyline<3> path({end - blend_s * rate, end}, {blend_s}, blend_s);
  return CylinderPath(radius_m, std::move(path), {0.0, blend_s}, blend_s);
}

CylinderPath CylinderPath::Through(double radius_m, const std::vector<CylinderWaypoint>& waypoints,
                                   const MotionLimits& limits) {
  UAVRECON_CHECK(radius_m > 0 && !waypoints.empty());
  const double blend_s = limits.blend_time_s;
  std::vector<Eigen::Vector3d> points;
  std::vector<double> durations_s;
  std::vector<int> arrival_knots;
  std::vector<bool> dwells;
  for (size_t k = 0; k < waypoints.size(); ++k) {
    const CylinderWaypoint& w = waypoints[k];
    const Eigen::Vector3d point(w.theta_rad, w.z_m, w.pitch_rad);
    if (!points.empty()) {
      const Eigen::Vector3d delta = point - points.back();
      // Thesis eq. 3.1-3.3: omega about the axis and V_z along it, both at once when needed.
      durations_s.push_back(LegDuration_s({std::abs(delta.x()) / limits.angular_velocity_rad_s,
                                           std::abs(delta.y()) / limits.vertical_velocity_m_s,
                                           std::abs(delta.z()) / limits.pitch_rate_rad_s},
                                          blend_s));
    }
    points.push_back(point);
    arrival_knots.push_back(static_cast<int>(points.size()) - 1);
    dwells.push_back(w.dwell_s > 0.0);
    if (w.dwell_s > 0.0) {
      // A zero-motion leg: the stop blend ends half a window after the knot and the start
      // blend begins half a window before the next, so the vehicle rests for dwell_s.
      points.push_back(point);
      durations_s.push_back(w.dwell_s + blend_s);
    }
  }
  BlendedPolyline<3> path(std::move(points), std::move(durations_s), blend_s);
  std::vector<double> arrivals_s;
  for (size_t k = 0; k < arrival_knots.size(); ++k) {
    arrivals_s.push_back(path.knot_time_s(arrival_knots[k]) + (dwells[k] ? 0.5 * blend_s : 0.0));
  }
  arrivals_s.front() = 0.0;  // the vehicle starts on waypoint 0
  return CylinderPath(radius_m, std::move(path), std::move(arrivals_s));
}

CylinderPath CylinderPath::Helix(double radius_m, double theta0_rad, double z0_m, double rotations,
                                 double height_m, double pitch_rad, const MotionLimits& limits) {
  UAVRECON_CHECK(radius_m > 0 && rotations > 0);
  const double turn_rad = 2.0 * std::numbers::pi * rotations;
  // Thesis 3.1: "all the three equations are triggered simultaneously"; the rotation at
  // omega sets the time and the climb follows from it.
  const double duration_s = std::max(turn_rad / limits.angular_velocity_rad_s, limits.blend_time_s);
  std::vector<Eigen::Vector3d> points = {
      Eigen::Vector3d(theta0_rad, z0_m, pitch_rad),
      Eigen::Vector3d(theta0_rad + turn_rad, z0_m + height_m, pitch_rad)};
  BlendedPolyline<3> path(std::move(points), {duration_s}, limits.blend_time_s);
  std::vector<double> arrivals_s = {0.0, path.duration_s()};
  return CylinderPath(radius_m, std::move(path), std::move(arrivals_s));
}

geometry::PoseSetpoint CylinderPath::Evaluate(double t_s) const {
  const BlendedPolyline<3>::Sample s = path_.Evaluate(std::max(t_s, 0.0) + time_offset_s_);
  const double theta = s.value.x();
  const double c = std::cos(theta);
  const double sn = std::sin(theta);
  const double w = s.rate.x();
  const double alpha = s.acceleration.x();
  geometry::PoseSetpoint out;
  out.position_m = Eigen::Vector3d(radius_m_ * c, radius_m_ * sn, s.value.y());
  out.velocity_m_s = Eigen::Vector3d(-radius_m_ * sn * w, radius_m_ * c * w, s.rate.y());
  // Tangential (r * alpha) plus centripetal (r * omega^2 towards the axis) acceleration.
  out.acceleration_m_s2 =
      Eigen::Vector3d(-radius_m_ * (c * w * w + sn * alpha), -radius_m_ * (sn * w * w - c * alpha),
                      s.acceleration.y());
  // Facing the axis: yaw = theta + pi, so the yaw rate is the angular rate.
  out.yaw_rad = geometry::WrapToPi(theta + std::numbers::pi);
  out.yaw_rate_rad_s = w;
  out.pitch_rad = s.value.z();
  return out;
}

LinePath LinePath::Through(const std::vector<LineWaypoint>& waypoints, const MotionLimits& limits) {
  UAVRECON_CHECK(!waypoints.empty());
  using Vector5 = BlendedPolyline<5>::Vector;
  std::vector<Vector5> points;
  std::vector<double> durations_s;
  for (const LineWaypoint& w : waypoints) {
    Vector5 point;
    point << w.position_m, w.yaw_rad, w.pitch_rad;
    if (!points.empty()) {
      const Vector5& previous = points.back();
      point(3) = previous(3) + geometry::WrapToPi(w.yaw_rad - previous(3));  // shorter turn
      const Vector5 delta = point - previous;
      durations_s.push_back(LegDuration_s({delta.head<2>().norm() / limits.horizontal_velocity_m_s,
                                           std::abs(delta(2)) / limits.vertical_velocity_m_s,
                                           std::abs(delta(3)) / limits.yaw_rate_rad_s,
                                           std::abs(delta(4)) / limits.pitch_rate_rad_s},
                                          limits.blend_time_s));
    }
    points.push_back(point);
  }
  return LinePath(
      BlendedPolyline<5>(std::move(points), std::move(durations_s), limits.blend_time_s));
}

geometry::PoseSetpoint LinePath::Evaluate(double t_s) const {
  const BlendedPolyline<5>::Sample s = path_.Evaluate(t_s);
  geometry::PoseSetpoint out;
  out.position_m = s.value.head<3>();
  out.velocity_m_s = s.rate.head<3>();
  out.acceleration_m_s2 = s.acceleration.head<3>();
  out.yaw_rad = geometry::WrapToPi(s.value(3));
  out.yaw_rate_rad_s = s.rate(3);
  out.pitch_rad = s.value(4);
  return out;
}

Trajectory::Trajectory(const geometry::PoseSetpoint& initial)
    : initial_(initial), end_setpoint_(initial) {
  initial_.velocity_m_s.setZero();
  initial_.acceleration_m_s2.setZero();
  initial_.yaw_rate_rad_s = 0.0;
  end_setpoint_ = initial_;
}

double Trajectory::Append(Path path, double earliest_start_s) {
  const double start_s =
      paths_.empty() ? earliest_start_s : std::max(earliest_start_s, end_time_s_);
  const double duration_s = std::visit([](const auto& p) { return p.duration_s(); }, path);
  end_setpoint_ = std::visit([duration_s](const auto& p) { return p.Evaluate(duration_s); }, path);
  end_time_s_ = start_s + duration_s;
  paths_.push_back({start_s, std::move(path)});
  return start_s;
}

void Trajectory::ReplaceFrom(double t_s, Path path) {
  while (!paths_.empty() && paths_.back().start_s >= t_s) paths_.pop_back();
  end_time_s_ = t_s;
  Append(std::move(path), t_s);
}

geometry::PoseSetpoint Trajectory::At(double t_s) const {
  if (paths_.empty() || t_s < paths_.front().start_s) return initial_;
  // The last path that has started; between paths it holds its end pose at rest.
  auto it = std::upper_bound(paths_.begin(), paths_.end(), t_s,
                             [](double t, const Scheduled& s) { return t < s.start_s; });
  const Scheduled& active = *std::prev(it);
  const double local_s = t_s - active.start_s;
  return std::visit([local_s](const auto& p) { return p.Evaluate(local_s); }, active.path);
}

}  // namespace uavrecon::planner
