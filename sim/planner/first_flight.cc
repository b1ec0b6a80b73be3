#include "sim/planner/first_flight.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/planner/voxel_density.h"

namespace uavrecon::planner {

ObservedTop MeasureObservedTop(const std::vector<Eigen::Vector3f>& cloud_m, double resolution_m,
                               int min_support_points, double min_z_m) {
  const VoxelSupport support(cloud_m, resolution_m);
  ObservedTop top;
  top.top_z_m = -std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector3f> surface;
  surface.reserve(cloud_m.size());
  for (const Eigen::Vector3f& p : cloud_m) {
    if (p.z() < min_z_m || support.PointsAround(p) < min_support_points) continue;
    surface.push_back(p);
    top.top_z_m = std::max(top.top_z_m, double{p.z()});
  }
  top.points = static_cast<int64_t>(surface.size());
  if (surface.empty()) {
    top.top_z_m = 0.0;
    return top;
  }
  for (const Eigen::Vector3f& p : surface) {
    if (p.z() >= top.top_z_m - resolution_m) {
      top.top_radius_m = std::max(top.top_radius_m, double{p.head<2>().norm()});
    }
  }
  return top;
}

TopLoop SizeFreeClimb::LoopFor(const ObservedTop& top) const {
  TopLoop loop;
  loop.top_z_m = top.top_z_m;
  loop.standoff_m = std::max(options_.polar_radius_m - top.top_radius_m, 0.5);
  loop.z_m = std::clamp(top.top_z_m + options_.top_margin_m, options_.min_z_m, options_.max_z_m);
  // The rim a third of the half field of view above the axis: the upper third of the view is
  // what lies beyond the top (its far side, the ground behind), the rest is the object.
  const double rim_below_rad = std::atan2(loop.z_m - top.top_z_m, loop.standoff_m);
  loop.pitch_rad =
      std::clamp(rim_below_rad + options_.vertical_half_fov_rad / 3.0, 0.0, options_.max_pitch_rad);
  return loop;
}

std::optional<TopLoop> SizeFreeClimb::Observe(double sim_time_s, const ObservedTop& top,
                                              double camera_z_m, double camera_pitch_rad) {
  if (top.points < options_.min_points) return std::nullopt;
  history_.emplace_back(sim_time_s, top.top_z_m);
  while (history_.size() > 1 && history_[1].first <= sim_time_s - options_.settle_s) {
    history_.pop_front();
  }
  // Settled: the top has been watched for settle_s and rose less than settle_rise_m (while
  // the object reaches the view's edge, its observed top climbs with the camera).
  const bool watched_long_enough = sim_time_s - history_.front().first >= options_.settle_s;
  const bool settled = watched_long_enough && top.top_z_m - history_.front().second < options_.settle_rise_m;
  // In view: the top is seen at most half the half field of view above the optical axis. The
  // upper part of the view is not trusted to show the top: ORB finds no keypoint within its
  // patch radius of the border (about 4.7 deg of the default camera) and the support rule
  // thins the highest voxels, so an object that goes on above the view looks topped there.
  const double standoff_m = std::max(options_.polar_radius_m - top.top_radius_m, 0.5);
  const double top_elevation_rad = std::atan2(top.top_z_m - camera_z_m, standoff_m);
  const bool in_view = top_elevation_rad <= 0.5 * options_.vertical_half_fov_rad - camera_pitch_rad;
  if (!(settled && in_view)) return std::nullopt;
  return LoopFor(top);
}

}  // namespace uavrecon::planner
