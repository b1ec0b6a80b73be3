#include "sim/planner/coverage_views.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"
#include "sim/planner/nbv_ordering.h"

namespace uavrecon::planner {
namespace {

double Bearing(const Eigen::Vector3d& position_m) { return std::atan2(position_m.y(), position_m.x()); }

ViewPose ViewAt(double radius_m, double theta_rad, double z_m, double pitch_rad) {
  ViewPose view;
  view.position_m = Eigen::Vector3d(radius_m * std::cos(theta_rad), radius_m * std::sin(theta_rad), z_m);
  view.yaw_rad = geometry::YawFacingAxis(view.position_m);
  view.pitch_rad = pitch_rad;
  return view;
}

// Time for one surface's move: the slowest of turn, climb and pitch.
double SurfaceMove_s(double dtheta_rad, double dz_m, double dpitch_rad, const MotionLimits& limits) {
  return std::max({std::abs(dtheta_rad) / limits.angular_velocity_rad_s, std::abs(dz_m) / limits.vertical_velocity_m_s,
                   std::abs(dpitch_rad) / limits.pitch_rate_rad_s});
}

}  // namespace

std::vector<CoverageView> CandidateViewPoses(const CoverageCandidateOptions& options) {
  std::vector<CoverageView> views;
  const int bearings = std::max(1, static_cast<int>(std::lround(2.0 * std::numbers::pi / options.bearing_step_rad)));
  const double step_rad = 2.0 * std::numbers::pi / bearings;
  const int heights = std::max(0, static_cast<int>(std::floor((options.max_z_m - options.min_z_m) /
                                                              options.height_step_m + 1e-9))) + 1;
  auto add = [&](const ViewPose& view, bool on_ring) {
    CoverageView candidate;
    candidate.view = view;
    candidate.on_ring = on_ring;
    views.push_back(std::move(candidate));
  };
  for (int h = 0; h < heights; ++h) {
    const double z_m = std::min(options.min_z_m + h * options.height_step_m, options.max_z_m);
    for (int b = 0; b < bearings; ++b) {
      for (const double pitch_rad : options.pitches_rad) {
        add(ViewAt(options.polar_radius_m, b * step_rad, z_m, pitch_rad), false);
      }
    }
  }
  if (options.ring_radius_m > 0.0) {
    for (int b = 0; b < bearings; ++b) {
      add(ViewAt(options.ring_radius_m, b * step_rad, options.ring_z_m, options.ring_pitch_rad), true);
    }
  }
  return views;
}

Eigen::Isometry3d CameraPoseOfView(const ViewPose& view, const PlannerCamera& camera) {
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  T_world_body.translation() = view.position_m;
  T_world_body.linear() = geometry::BodyRotationFromYawPitch(view.yaw_rad, view.pitch_rad);
  return T_world_body * camera.T_body_camera;
}

std::vector<CoverageView> EvaluateCandidateViews(const occupancy::OccupancyGrid& grid,
                                                 std::span<const occupancy::FrontierVoxel> frontier,
                                                 const CoverageCandidateOptions& options,
                                                 const PlannerCamera& camera,
                                                 const occupancy::ViewGainOptions& gain) {
  std::vector<CoverageView> views = CandidateViewPoses(options);
  const std::vector<Eigen::Vector3d> occupied = occupancy::OccupiedCentres(grid);
  for (CoverageView& candidate : views) {
    const Eigen::Isometry3d T_world_camera = CameraPoseOfView(candidate.view, camera);
    candidate.visible = occupancy::VisibleFrontier(grid, frontier, camera.model, T_world_camera, gain);
    if (static_cast<int>(candidate.visible.size()) >= options.min_gain_voxels) {
      candidate.close_share = occupancy::CloseStructureShare(occupied, grid.resolution_m(), camera.model,
                                                             T_world_camera, camera.close_range_m);
      if (candidate.close_share < options.min_close_share) candidate.visible.clear();
    }
  }
  return views;
}

double CoverageFlightTime_s(const CoverageView& a, const CoverageView& b, const CoverageSelectionOptions& options) {
  const MotionLimits& limits = options.limits;
  const double turn_rad = ShorterTurn_rad(Bearing(a.view.position_m), Bearing(b.view.position_m));
  const double dpitch_rad = b.view.pitch_rad - a.view.pitch_rad;
  if (a.on_ring == b.on_ring) {
    return SurfaceMove_s(turn_rad, b.view.position_m.z() - a.view.position_m.z(), dpitch_rad, limits);
  }
  // Between the surfaces: climb (or descend) on the cylinder at the ring's height, the radial
  // move, then the turn on the arriving surface.
  const CoverageView& on_cylinder = a.on_ring ? b : a;
  const double climb_s = std::abs(options.ring_z_m - on_cylinder.view.position_m.z()) / limits.vertical_velocity_m_s;
  const double radial_s = std::abs(options.polar_radius_m - options.ring_radius_m) / limits.horizontal_velocity_m_s;
  return climb_s + radial_s + SurfaceMove_s(turn_rad, 0.0, dpitch_rad, limits);
}

CoverageSelection SelectCoverageViews(std::span<const CoverageView> candidates, int frontier_size,
                                      const CoverageView& from, const CoverageSelectionOptions& options) {
  CoverageSelection selection;
  for (const CoverageView& c : candidates) selection.best_gain = std::max<int>(selection.best_gain, c.visible.size());
  if (selection.best_gain < options.min_gain_voxels) return selection;
  std::vector<char> covered(frontier_size, 0);
  std::vector<char> picked(candidates.size(), 0);
  const CoverageView* previous = &from;
  while (static_cast<int>(selection.order.size()) < options.max_views) {
    int best = -1;
    int best_gain = 0;
    double best_score = 0.0;
    for (size_t i = 0; i < candidates.size(); ++i) {
      if (picked[i]) continue;
      int gain = 0;
      for (const int voxel : candidates[i].visible) gain += covered[voxel] ? 0 : 1;
      if (gain < options.min_gain_voxels) continue;
      const double score = gain / (CoverageFlightTime_s(*previous, candidates[i], options) + options.cost_offset_s);
      if (score > best_score) {
        best = static_cast<int>(i);
        best_gain = gain;
        best_score = score;
      }
    }
    if (best < 0) break;
    picked[best] = 1;
    for (const int voxel : candidates[best].visible) covered[voxel] = 1;
    selection.order.push_back(best);
    selection.new_gain.push_back(best_gain);
    previous = &candidates[best];
  }
  return selection;
}

std::vector<int> OrderCoverageViews(std::span<const CoverageView> views, const CoverageView& from,
                                    const CoverageSelectionOptions& options) {
  const int n = static_cast<int>(views.size());
  if (n == 0) return {};
  // Node 0 is `from`, nodes 1..n the views; the open path starts at node 0.
  auto node = [&](int i) -> const CoverageView& { return i == 0 ? from : views[i - 1]; };
  std::vector<double> cost((n + 1) * (n + 1), 0.0);
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) cost[i * (n + 1) + j] = i == j ? 0.0 : CoverageFlightTime_s(node(i), node(j), options);
  }
  auto c = [&](int i, int j) { return cost[i * (n + 1) + j]; };
  // Nearest neighbour (ties to the lower index).
  std::vector<int> path = {0};
  std::vector<char> used(n + 1, 0);
  used[0] = 1;
  for (int step = 0; step < n; ++step) {
    int best = -1;
    for (int j = 1; j <= n; ++j) {
      if (!used[j] && (best < 0 || c(path.back(), j) < c(path.back(), best))) best = j;
    }
    used[best] = 1;
    path.push_back(best);
  }
  // 2-opt on the open path: reverse path[i..j] when that shortens it (flight times are
  // symmetric); first improvement, repeated until none is left.
  const double kMinGain_s = 1e-9;
  for (bool improved = true; improved;) {
    improved = false;
    for (int i = 1; i < n; ++i) {
      for (int j = i + 1; j <= n; ++j) {
        const double before = c(path[i - 1], path[i]) + (j < n ? c(path[j], path[j + 1]) : 0.0);
        const double after = c(path[i - 1], path[j]) + (j < n ? c(path[i], path[j + 1]) : 0.0);
        if (after < before - kMinGain_s) {
          std::reverse(path.begin() + i, path.begin() + j + 1);
          improved = true;
        }
      }
    }
  }
  std::vector<int> order;
  order.reserve(n);
  for (int k = 1; k <= n; ++k) order.push_back(path[k] - 1);
  return order;
}

double CoverageTourTime_s(std::span<const CoverageView> views, std::span<const int> order, const CoverageView& from,
                          const CoverageSelectionOptions& options) {
  double total_s = 0.0;
  const CoverageView* previous = &from;
  for (const int index : order) {
    total_s += CoverageFlightTime_s(*previous, views[index], options);
    previous = &views[index];
  }
  return total_s;
}

namespace {

// Builds the tour leg by leg, tracking where the vehicle is.
class TourBuilder {
 public:
  TourBuilder(const geometry::PoseSetpoint& from, const CoverageSelectionOptions& options,
              const MotionLimits& ring_limits)
      : options_(options), ring_limits_(ring_limits), theta_(Bearing(from.position_m)),
        z_(from.position_m.z()), pitch_(from.pitch_rad) {}

  void FlyRun(std::span<const CoverageView> run, std::vector<double>* arrival_s) {
    const bool ring = run.front().on_ring;
    if (ring && !on_ring_) MoveOntoRing(run.front().view.pitch_rad);
    if (!ring && on_ring_) MoveOffRing();
    const double radius_m = ring ? options_.ring_radius_m : options_.polar_radius_m;
    std::vector<CylinderWaypoint> waypoints = {{theta_, z_, pitch_, 0.0}};
    for (const CoverageView& view : run) {
      const double theta = waypoints.back().theta_rad + ShorterTurn_rad(waypoints.back().theta_rad, Bearing(view.view.position_m));
      waypoints.push_back({theta, view.view.position_m.z(), view.view.pitch_rad, 0.0});
    }
    CylinderPath path = CylinderPath::Through(radius_m, waypoints, ring ? ring_limits_ : options_.limits);
    for (size_t k = 0; k < run.size(); ++k) arrival_s->push_back(elapsed_s_ + path.ArrivalTime_s(static_cast<int>(k) + 1));
    theta_ = waypoints.back().theta_rad;
    z_ = waypoints.back().z_m;
    pitch_ = waypoints.back().pitch_rad;
    Add(std::move(path));
  }

  void Finish() {
    if (on_ring_) MoveOffRing();
  }

  std::vector<Trajectory::Path> TakePaths() { return std::move(paths_); }

 private:
  void Add(Trajectory::Path path) {
    elapsed_s_ += std::visit([](const auto& p) { return p.duration_s(); }, path);
    paths_.push_back(std::move(path));
  }

  // On the cylinder up (or down) to the ring's height, then radially in, above the top. The
  // climb pitches down to the ring's pitch on the way: still looking level (or up) when above
  // the top, the camera would see sky and far ground, and SLAM loses track (a seed-1 dome
  // mission did, climbing at -10 deg).
  void MoveOntoRing(double ring_pitch_rad) {
    if (std::abs(z_ - options_.ring_z_m) > 1e-6 || std::abs(pitch_ - ring_pitch_rad) > 1e-9) {
      CylinderPath climb = CylinderPath::Through(
          options_.polar_radius_m, {{theta_, z_, pitch_, 0.0}, {theta_, options_.ring_z_m, ring_pitch_rad, 0.0}},
          options_.limits);
      Add(std::move(climb));
      z_ = options_.ring_z_m;
      pitch_ = ring_pitch_rad;
    }
    Add(Radial(options_.polar_radius_m, options_.ring_radius_m));
    on_ring_ = true;
  }

  void MoveOffRing() {
    Add(Radial(options_.ring_radius_m, options_.polar_radius_m));
    on_ring_ = false;
  }

  LinePath Radial(double from_radius_m, double to_radius_m) const {
    const Eigen::Vector3d direction(std::cos(theta_), std::sin(theta_), 0.0);
    const Eigen::Vector3d a = from_radius_m * direction + Eigen::Vector3d(0, 0, z_);
    const Eigen::Vector3d b = to_radius_m * direction + Eigen::Vector3d(0, 0, z_);
    const double yaw = geometry::YawFacingAxis(a);
    return LinePath::Through({{a, yaw, pitch_}, {b, yaw, pitch_}}, options_.limits);
  }

  const CoverageSelectionOptions& options_;
  const MotionLimits& ring_limits_;
  double theta_;
  double z_;
  double pitch_;
  bool on_ring_ = false;
  double elapsed_s_ = 0.0;
  std::vector<Trajectory::Path> paths_;
};

}  // namespace

CoverageTourFlight BuildCoverageTour(const geometry::PoseSetpoint& from, std::span<const CoverageView> views,
                                     const CoverageSelectionOptions& options, const MotionLimits& ring_limits) {
  CoverageTourFlight flight;
  TourBuilder builder(from, options, ring_limits);
  size_t start = 0;
  while (start < views.size()) {
    size_t end = start + 1;
    while (end < views.size() && views[end].on_ring == views[start].on_ring) ++end;
    builder.FlyRun(views.subspan(start, end - start), &flight.arrival_s);
    start = end;
  }
  builder.Finish();
  flight.paths = builder.TakePaths();
  return flight;
}

}  // namespace uavrecon::planner
