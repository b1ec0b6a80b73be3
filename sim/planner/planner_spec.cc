#include "sim/planner/planner_spec.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace uavrecon::planner {

using uavrecon::v1::PlannerSpec;

absl::Status ValidatePlannerSpec(const PlannerSpec& spec) {
  std::vector<std::string> problems;
  const auto check = [&problems](bool ok, const char* field, const char* rule, double value) {
    if (!ok || !std::isfinite(value)) {
      problems.push_back(absl::StrCat("planner.", field, " must be ", rule, ", got ", value));
    }
  };
  const int strategy = spec.strategy();
  if (strategy < uavrecon::v1::HELIX || strategy > uavrecon::v1::DENSITY_NBV_PLUS) {
    problems.push_back(absl::StrCat("planner.strategy must be set, got ", strategy));
  }
  check(spec.polar_radius_m() > 0, "polar_radius_m", "> 0", spec.polar_radius_m());
  check(spec.angular_velocity_rad_s() > 0, "angular_velocity_rad_s", "> 0",
        spec.angular_velocity_rad_s());
  check(spec.vertical_velocity_m_s() > 0, "vertical_velocity_m_s", "> 0",
        spec.vertical_velocity_m_s());
  check(spec.initial_height_m() >= 0, "initial_height_m", ">= 0", spec.initial_height_m());
  check(spec.helix_height_m() > 0, "helix_height_m", "> 0", spec.helix_height_m());
  check(spec.initial_helix_rotations() > 0, "initial_helix_rotations", "> 0",
        spec.initial_helix_rotations());
  check(spec.baseline_helix_rotations() > 0, "baseline_helix_rotations", "> 0",
        spec.baseline_helix_rotations());
  check(spec.double_helix_rotations_per_leg() > 0, "double_helix_rotations_per_leg", "> 0",
        spec.double_helix_rotations_per_leg());
  check(std::abs(spec.helix_pitch_deg()) < 90, "helix_pitch_deg", "in (-90, 90)",
        spec.helix_pitch_deg());
  check(spec.voxel_resolution_m() > 0, "voxel_resolution_m", "> 0", spec.voxel_resolution_m());
  check(spec.nop_threshold() >= 1, "nop_threshold", ">= 1", spec.nop_threshold());
  check(std::isfinite(spec.nbv_z_offset_m()), "nbv_z_offset_m", "finite", spec.nbv_z_offset_m());
  check(std::abs(spec.nbv_pitch_deg()) < 90, "nbv_pitch_deg", "in (-90, 90)", spec.nbv_pitch_deg());
  check(spec.normal_neighbours() >= 3, "normal_neighbours", ">= 3", spec.normal_neighbours());
  const auto& crop = spec.crop_box();
  check(crop.radial_margin_m() >= 0 && crop.radial_margin_m() < spec.polar_radius_m(),
        "crop_box.radial_margin_m", "in [0, polar_radius_m)", crop.radial_margin_m());
  check(crop.max_z_m() > crop.min_z_m(), "crop_box.max_z_m", "> crop_box.min_z_m", crop.max_z_m());
  check(std::isfinite(crop.min_z_m()), "crop_box.min_z_m", "finite", crop.min_z_m());
  check(spec.dwell_time_s() >= 0, "dwell_time_s", ">= 0", spec.dwell_time_s());
  check(spec.update_period_s() > 0, "update_period_s", "> 0", spec.update_period_s());
  const auto& termination = spec.termination();
  check(termination.points_growth_threshold() >= 0, "termination.points_growth_threshold", ">= 0",
        termination.points_growth_threshold());
  check(termination.growth_window_s() > 0, "termination.growth_window_s", "> 0",
        termination.growth_window_s());
  check(termination.max_mission_time_s() > 0, "termination.max_mission_time_s", "> 0",
        termination.max_mission_time_s());
  if (strategy == uavrecon::v1::DENSITY_NBV_PLUS) {
    const auto& plus = spec.nbv_plus();
    check(plus.max_visits_per_voxel() >= 1, "nbv_plus.max_visits_per_voxel", ">= 1",
          plus.max_visits_per_voxel());
    check(!plus.adapt_geometry() || plus.standoff_m() > 0, "nbv_plus.standoff_m",
          "> 0 with adapt_geometry", plus.standoff_m());
    check(!plus.cover_top() || (plus.top_pitch_deg() > 0 && plus.top_pitch_deg() < 90),
          "nbv_plus.top_pitch_deg", "in (0, 90) with cover_top", plus.top_pitch_deg());
    check(plus.min_support_points() >= 0, "nbv_plus.min_support_points", ">= 0",
          plus.min_support_points());
    check(plus.top_view_max_distance_m() >= 0, "nbv_plus.top_view_max_distance_m", ">= 0",
          plus.top_view_max_distance_m());
  }
  if (problems.empty()) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrJoin(problems, "; "));
}

MotionLimits LimitsForRadius(const PlannerSpec& spec, double radius_m) {
  MotionLimits limits;
  limits.angular_velocity_rad_s = spec.angular_velocity_rad_s();
  limits.vertical_velocity_m_s = spec.vertical_velocity_m_s();
  limits.horizontal_velocity_m_s = spec.angular_velocity_rad_s() * radius_m;
  limits.yaw_rate_rad_s = spec.angular_velocity_rad_s();
  limits.pitch_rate_rad_s = spec.angular_velocity_rad_s();
  const double speed_m_s = std::max(limits.horizontal_velocity_m_s, limits.vertical_velocity_m_s);
  // A smoothstep from 0 to v over T peaks at 1.5 v / T.
  limits.blend_time_s = std::max(kMinBlendTime_s, 1.5 * speed_m_s / kMaxBlendAcceleration_m_s2);
  return limits;
}

}  // namespace uavrecon::planner
