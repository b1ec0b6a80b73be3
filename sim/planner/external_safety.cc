#include "sim/planner/external_safety.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_format.h"
#include "sim/planner/voxel_density.h"

namespace uavrecon::planner {
namespace {

constexpr double kMaxYaw_deg = 1e6;

}  // namespace

std::vector<Eigen::Vector3d> StandoffPoints(std::span<const MapPoint> map,
                                            const uavrecon::v1::PlannerSpec& spec) {
  const PolarCropBox box{spec.polar_radius_m() - spec.crop_box().radial_margin_m(),
                         spec.crop_box().min_z_m(), spec.crop_box().max_z_m()};
  const int min_observations =
      spec.map_source() == uavrecon::v1::DENSE ? 0 : spec.external().min_observations();
  std::vector<MapPoint> confirmed;
  for (const MapPoint& p : map) {
    if (p.observations >= min_observations) confirmed.push_back(p);
  }
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3f& p : CropToPolarBox(confirmed, box))
    points.push_back(p.cast<double>());
  return points;
}

double DistanceToSegment_m(const Eigen::Vector3d& point_m, const Eigen::Vector3d& a_m,
                           const Eigen::Vector3d& b_m) {
  const Eigen::Vector3d ab = b_m - a_m;
  const double length2 = ab.squaredNorm();
  const double u = length2 > 0.0 ? std::clamp((point_m - a_m).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (point_m - (a_m + u * ab)).norm();
}

std::optional<std::string> RefuseView(const Eigen::Vector3d& from_m,
                                      const uavrecon::v1::PlannerView& view,
                                      std::span<const Eigen::Vector3d> standoff_points,
                                      const uavrecon::v1::ExternalPlannerSpec& rules) {
  const Eigen::Vector3d to_m(view.position_m().x(), view.position_m().y(), view.position_m().z());
  if (!to_m.allFinite() || !std::isfinite(view.yaw_deg()) || !std::isfinite(view.pitch_deg()) ||
      !std::isfinite(view.dwell_s())) {
    return "position_m, yaw_deg, pitch_deg and dwell_s must be finite";
  }
  // Any heading may be given as any multiple of a turn away (the path turns the shorter way),
  // but not so far out that degrees lose their fraction.
  if (std::abs(view.yaw_deg()) > kMaxYaw_deg) {
    return absl::StrFormat("yaw_deg %g is outside [-%g, %g]", view.yaw_deg(), kMaxYaw_deg,
                           kMaxYaw_deg);
  }
  if (std::abs(view.pitch_deg()) > 45.0) {
    return absl::StrFormat("pitch_deg %g is outside [-45, 45] (the helix pitch's range)",
                           view.pitch_deg());
  }
  if (view.dwell_s() < 0.0 || view.dwell_s() > rules.max_dwell_s()) {
    return absl::StrFormat("dwell_s %g is outside [0, planner.external.max_dwell_s %g]",
                           view.dwell_s(), rules.max_dwell_s());
  }
  if (to_m.z() < rules.min_z_m() || to_m.z() > rules.max_z_m()) {
    return absl::StrFormat(
        "z %.3f m is outside the envelope [planner.external.min_z_m %g, max_z_m %g]", to_m.z(),
        rules.min_z_m(), rules.max_z_m());
  }
  const double horizontal_m = std::hypot(to_m.x(), to_m.y());
  if (horizontal_m > rules.max_horizontal_distance_m()) {
    return absl::StrFormat(
        "%.3f m from the object axis, beyond planner.external.max_horizontal_distance_m %g",
        horizontal_m, rules.max_horizontal_distance_m());
  }
  double closest_m = std::numeric_limits<double>::infinity();
  Eigen::Vector3d closest_point_m = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : standoff_points) {
    const double d = DistanceToSegment_m(p, from_m, to_m);
    if (d < closest_m) {
      closest_m = d;
      closest_point_m = p;
    }
  }
  if (closest_m < rules.min_standoff_m()) {
    return absl::StrFormat(
        "the leg from (%.2f, %.2f, %.2f) passes %.3f m from the mapped point (%.2f, %.2f, %.2f), "
        "below "
        "planner.external.min_standoff_m %g",
        from_m.x(), from_m.y(), from_m.z(), closest_m, closest_point_m.x(), closest_point_m.y(),
        closest_point_m.z(), rules.min_standoff_m());
  }
  return std::nullopt;
}

}  // namespace uavrecon::planner
