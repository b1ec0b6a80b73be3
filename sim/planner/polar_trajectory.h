// Smooth motion on the polar cylinder (thesis 3.1, equations 3.1-3.3) and straight moves for
// take-off and return, as time-parameterised setpoint trajectories with velocity and
// acceleration feed-forward.
//
// Every path is a polyline through waypoints in its own coordinates ((theta, z, pitch) on the
// cylinder; (x, y, z, yaw, pitch) for straight moves). Each leg is flown at constant rate, and
// every rate change (start, corner, stop) is blended by a cubic smoothstep of the velocity
// over `blend_time_s` centred on the waypoint's nominal pass time. The blend is antisymmetric,
// so outside the blend windows the path is exactly on the nominal polyline: a path starts and
// ends at rest exactly at its first and last waypoint, cruises at exactly the leg rate, and
// cuts corners only inside the blend window. Velocity and acceleration are continuous; the
// peak acceleration of a rate change dv is 1.5 * dv / blend_time_s.
//
// All types here are immutable values after construction: thread-compatible, safe to share
// for concurrent const use.
#ifndef UAVRECON_SIM_PLANNER_POLAR_TRAJECTORY_H_
#define UAVRECON_SIM_PLANNER_POLAR_TRAJECTORY_H_

#include <Eigen/Core>
#include <variant>
#include <vector>

#include "base/check.h"
#include "sim/geometry/setpoint.h"

namespace uavrecon::planner {

// Rate limits of a path. Every leg takes the longest of the times its coordinates need at
// these rates, and at least `blend_time_s` (so blend windows never overlap).
struct MotionLimits {
  double angular_velocity_rad_s = 0.2;   // about the cylinder axis (thesis omega)
  double vertical_velocity_m_s = 0.2;    // thesis V_z
  double horizontal_velocity_m_s = 0.8;  // straight horizontal moves
  double yaw_rate_rad_s = 0.2;
  double pitch_rate_rad_s = 0.2;
  double blend_time_s = 2.0;  // > 0
};

// A polyline in R^N flown with smoothstep-blended rate changes (see the file comment).
template <int N>
class BlendedPolyline {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  struct Sample {
    Vector value = Vector::Zero();
    Vector rate = Vector::Zero();
    Vector acceleration = Vector::Zero();
  };

  // Requires: waypoints non-empty, leg_durations_s.size() == waypoints.size() - 1, every
  // duration >= blend_time_s > 0 (UAVRECON_CHECK, in every build).
  BlendedPolyline(std::vector<Vector> waypoints, std::vector<double> leg_durations_s,
                  double blend_time_s);

  // Time from the start of motion (local time 0, at rest on waypoint 0) to rest on the last.
  double duration_s() const { return knot_times_s_.back() + 0.5 * blend_time_s_; }
  // Nominal time the path passes waypoint k (the centre of its blend window).
  double knot_time_s(int k) const { return knot_times_s_[k]; }
  int waypoint_count() const { return static_cast<int>(waypoints_.size()); }
  const Vector& waypoint(int k) const { return waypoints_[k]; }
  double blend_time_s() const { return blend_time_s_; }

  // Value, rate and acceleration at local time t_s; at rest on the ends outside [0, duration].
  Sample Evaluate(double t_s) const;

 private:
  Vector LegVelocity(int leg) const;  // zero before the first and after the last leg

  std::vector<Vector> waypoints_;
  std::vector<Vector> leg_velocities_;
  std::vector<double> knot_times_s_;
  double blend_time_s_;
};

// One waypoint on the cylinder. `theta_rad` is unwrapped: the path turns by the difference
// of consecutive thetas, so callers choose the direction (thesis Algorithm 4).
struct CylinderWaypoint {
  double theta_rad = 0.0;
  double z_m = 0.0;
  double pitch_rad = 0.0;
  double dwell_s = 0.0;  // time at rest on this waypoint (thesis 3.5); 0 flies through
};

// A path on the cylinder x^2 + y^2 = radius^2 (thesis eq. 3.1-3.3), camera yawed to the axis.
class CylinderPath {
 public:
  // Leg durations from `limits`; a waypoint with dwell_s > 0 is held at rest for dwell_s.
  // Requires: radius_m > 0, waypoints non-empty.
  static CylinderPath Through(double radius_m, const std::vector<CylinderWaypoint>& waypoints,
                              const MotionLimits& limits);
  // Thesis 3.2: a helix of `rotations` (> 0, counter-clockwise) from (theta0, z0) that climbs
  // `height_m` (negative descends). It cruises at exactly limits.angular_velocity_rad_s, so
  // the climb rate is height * omega / (2 pi rotations), whatever the vertical limit.
  static CylinderPath Helix(double radius_m, double theta0_rad, double z0_m, double rotations,
                            double height_m, double pitch_rad, const MotionLimits& limits);

  // A stop from `from` (a setpoint on this cylinder, moving) to rest: the rates fall to zero
  // by the smoothstep blend of limits.blend_time_s, so velocity stays continuous (acceleration
  // too when `from` has none beyond the centripetal term, i.e. outside a blend window).
  // The stop covers half the blend time at the initial rates.
  static CylinderPath StopFrom(double radius_m, const geometry::PoseSetpoint& from,
                               const MotionLimits& limits);

  double duration_s() const { return path_.duration_s() - time_offset_s_; }
  double radius_m() const { return radius_m_; }
  // Local time at which the vehicle is at input waypoint k (at rest there for a dwell).
  double ArrivalTime_s(int k) const { return arrival_times_s_[k]; }
  geometry::PoseSetpoint Evaluate(double t_s) const;

 private:
  CylinderPath(double radius_m, BlendedPolyline<3> path, std::vector<double> arrival_times_s,
               double time_offset_s = 0.0);

  double radius_m_;
  BlendedPolyline<3> path_;  // (theta, z, pitch)
  std::vector<double> arrival_times_s_;
  double time_offset_s_;  // local time 0 evaluates the polyline at this time
};

// One waypoint of a straight move. Yaws are unwrapped along the path (shorter turn).
struct LineWaypoint {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;
};

// Straight legs in Cartesian space (take-off onto the cylinder, return, radius changes).
class LinePath {
 public:
  // Requires: waypoints non-empty.
  static LinePath Through(const std::vector<LineWaypoint>& waypoints, const MotionLimits& limits);

  double duration_s() const { return path_.duration_s(); }
  geometry::PoseSetpoint Evaluate(double t_s) const;

 private:
  explicit LinePath(BlendedPolyline<5> path) : path_(std::move(path)) {}
  BlendedPolyline<5> path_;  // (x, y, z, yaw, pitch)
};

// A sequence of paths flown back to back. Every path starts and ends at rest, so velocity is
// continuous across joins as long as each path starts where the previous one ended (callers
// build the next path from EndSetpoint()). Before the first path and after the last the
// trajectory holds its end pose at rest.
class Trajectory {
 public:
  using Path = std::variant<CylinderPath, LinePath>;

  // Holds `initial` (velocities are zeroed) until the first path.
  explicit Trajectory(const geometry::PoseSetpoint& initial);

  // Appends `path` to start at max(earliest_start_s, end_time_s()); returns its start time.
  double Append(Path path, double earliest_start_s);
  // Drops everything planned after t_s and flies `path` from t_s instead. `path` must start
  // in the state At(t_s) (e.g. CylinderPath::StopFrom(At(t_s))) for continuity.
  void ReplaceFrom(double t_s, Path path);
  // Time at which the last path ends (the hold time if none).
  double end_time_s() const { return end_time_s_; }
  // The final pose, at rest.
  const geometry::PoseSetpoint& EndSetpoint() const { return end_setpoint_; }
  // O(log paths) evaluation; cheap enough for the physics rate.
  geometry::PoseSetpoint At(double t_s) const;

 private:
  struct Scheduled {
    double start_s;
    Path path;
  };
  std::vector<Scheduled> paths_;
  geometry::PoseSetpoint initial_;
  geometry::PoseSetpoint end_setpoint_;
  double end_time_s_ = 0.0;
};

// ---------------------------------------------------------------------------------------------
// Implementation of the template.

template <int N>
BlendedPolyline<N>::BlendedPolyline(std::vector<Vector> waypoints,
                                    std::vector<double> leg_durations_s, double blend_time_s)
    : waypoints_(std::move(waypoints)), blend_time_s_(blend_time_s) {
  UAVRECON_CHECK(!waypoints_.empty() && leg_durations_s.size() == waypoints_.size() - 1 &&
                 blend_time_s_ > 0);
  knot_times_s_.reserve(waypoints_.size());
  knot_times_s_.push_back(0.5 * blend_time_s_);
  for (size_t leg = 0; leg + 1 < waypoints_.size(); ++leg) {
    const double duration_s = leg_durations_s[leg];
    UAVRECON_CHECK(duration_s >= blend_time_s_);
    leg_velocities_.push_back((waypoints_[leg + 1] - waypoints_[leg]) / duration_s);
    knot_times_s_.push_back(knot_times_s_.back() + duration_s);
  }
}

template <int N>
typename BlendedPolyline<N>::Vector BlendedPolyline<N>::LegVelocity(int leg) const {
  if (leg < 0 || leg >= static_cast<int>(leg_velocities_.size())) return Vector::Zero();
  return leg_velocities_[leg];
}

template <int N>
typename BlendedPolyline<N>::Sample BlendedPolyline<N>::Evaluate(double t_s) const {
  Sample sample;
  const int last = static_cast<int>(waypoints_.size()) - 1;
  if (last == 0 || t_s <= 0.0) {
    sample.value = waypoints_.front();
    return sample;
  }
  if (t_s >= duration_s()) {
    sample.value = waypoints_.back();
    return sample;
  }
  // Leg i holds t in [knot i, knot i+1); -1 before the first knot, `last` after the last.
  int lo = -1;
  int hi = last + 1;
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (knot_times_s_[mid] <= t_s) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const int leg = lo;
  if (leg < 0) {
    sample.value = waypoints_.front();
  } else if (leg >= last) {
    sample.value = waypoints_.back();
  } else {
    sample.value = waypoints_[leg] + leg_velocities_[leg] * (t_s - knot_times_s_[leg]);
    sample.rate = leg_velocities_[leg];
  }
  // At most one blend window is active: the one of the nearest knot.
  int knot;
  if (leg < 0) {
    knot = 0;
  } else if (leg >= last) {
    knot = last;
  } else {
    knot = (t_s - knot_times_s_[leg] < knot_times_s_[leg + 1] - t_s) ? leg : leg + 1;
  }
  const double tau_s = t_s - knot_times_s_[knot];
  const double half_s = 0.5 * blend_time_s_;
  if (tau_s > -half_s && tau_s < half_s) {
    const Vector dv = LegVelocity(knot) - LegVelocity(knot - 1);
    const double u = tau_s / blend_time_s_ + 0.5;
    // Smoothed step S(u) = 3u^2 - 2u^3, its integral R and derivative, against the sharp step.
    const double ramp_s = blend_time_s_ * (u * u * u - 0.5 * u * u * u * u);
    const double step = u * u * (3.0 - 2.0 * u);
    const double step_rate_1_s = 6.0 * u * (1.0 - u) / blend_time_s_;
    sample.value += dv * (ramp_s - std::max(tau_s, 0.0));
    sample.rate += dv * (step - (tau_s >= 0.0 ? 1.0 : 0.0));
    sample.acceleration = dv * step_rate_1_s;
  }
  return sample;
}

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_POLAR_TRAJECTORY_H_
