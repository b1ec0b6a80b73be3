// The rules of the vehicle, camera, SLAM and planner sections: the one place they are written.
// FindSpecProblems (validate.cc) applies them to a whole spec, and the module that consumes a
// section (Hexarotor::Create, StereoRenderer::Create, StereoSlam::Create, CreatePlanner)
// applies the same function to its own section.
#include <cmath>
#include <numbers>

#include "absl/strings/str_cat.h"
#include "sim/spec/checker.h"
#include "sim/spec/defaults.h"

namespace uavrecon::spec::internal {
namespace {

// Total rotor thrust along the vertical must exceed the weight by this factor, so the
// controller keeps authority for manoeuvres while hovering.
constexpr double kMinHoverThrustRatio = 1.25;
// Positions and wind that keep Bullet's single-precision world well conditioned.
constexpr double kMaxWorldSize_m = 10000.0;
constexpr double kMaxWind_m_s = 100.0;
// Tracking is lost below 100 close stereo inliers (sim/slam/types.h); fewer features can
// never be tracked.
constexpr int kMinFeatures = 100;

// Drag is applied explicitly once per physics step, which is stable only while its time
// constant (mass / drag, inertia / angular drag) is longer than the step.
void CheckDragStability(Checker& check, const uavrecon::v1::VehicleSpec& vehicle) {
  const double step_s = 1.0 / vehicle.physics_rate_hz();
  const auto& inertia = vehicle.inertia_kg_m2();
  const double min_inertia_kg_m2 = std::min({inertia.x(), inertia.y(), inertia.z()});
  if (vehicle.linear_drag_n_s_m() * step_s >= vehicle.mass_kg()) {
    check.Add("vehicle.linear_drag_n_s_m",
              absl::StrCat("is too large: its time constant mass / drag = ",
                           Num(vehicle.mass_kg() / vehicle.linear_drag_n_s_m()),
                           " s must exceed the physics step ", Num(step_s), " s; got ",
                           Num(vehicle.linear_drag_n_s_m())));
  }
  if (vehicle.angular_drag_n_m_s_rad() * step_s >= min_inertia_kg_m2) {
    check.Add("vehicle.angular_drag_n_m_s_rad",
              absl::StrCat("is too large: its time constant inertia / drag = ",
                           Num(min_inertia_kg_m2 / vehicle.angular_drag_n_m_s_rad()),
                           " s must exceed the physics step ", Num(step_s), " s; got ",
                           Num(vehicle.angular_drag_n_m_s_rad())));
  }
}

void CheckHover(Checker& check, const uavrecon::v1::VehicleSpec& vehicle) {
  const double tilt_rad = vehicle.rotor_tilt_deg() * std::numbers::pi / 180.0;
  const double vertical_thrust_n = 6.0 * vehicle.max_rotor_thrust_n() * std::cos(tilt_rad);
  const double needed_n = kMinHoverThrustRatio * vehicle.mass_kg() * kGravity_m_s2;
  if (vertical_thrust_n >= needed_n) return;
  check.Add("vehicle.max_rotor_thrust_n",
            absl::StrCat("is too low to hover with margin: six rotors at ", Num(vehicle.rotor_tilt_deg()),
                         " deg tilt give ", Num(vertical_thrust_n), " N upward, need at least ",
                         Num(needed_n), " N (", Num(kMinHoverThrustRatio), " x weight); got ",
                         Num(vehicle.max_rotor_thrust_n())));
}

}  // namespace

void CheckVehicle(Checker& check, const uavrecon::v1::VehicleSpec& vehicle) {
  const bool mass = check.AboveUpTo("vehicle.mass_kg", vehicle.mass_kg(), 0.0, 1000.0);
  const bool ix = check.Positive("vehicle.inertia_kg_m2.x", vehicle.inertia_kg_m2().x());
  const bool iy = check.Positive("vehicle.inertia_kg_m2.y", vehicle.inertia_kg_m2().y());
  const bool iz = check.Positive("vehicle.inertia_kg_m2.z", vehicle.inertia_kg_m2().z());
  check.AboveUpTo("vehicle.arm_length_m", vehicle.arm_length_m(), 0.0, 10.0);
  const bool tilt = check.InRange("vehicle.rotor_tilt_deg", vehicle.rotor_tilt_deg(), 0.0, 60.0);
  const bool thrust = check.Positive("vehicle.max_rotor_thrust_n", vehicle.max_rotor_thrust_n());
  check.InRange("vehicle.rotor_time_constant_s", vehicle.rotor_time_constant_s(), 0.0, 1.0);
  check.NonNegative("vehicle.rotor_drag_torque_m", vehicle.rotor_drag_torque_m());
  const bool linear_drag = check.NonNegative("vehicle.linear_drag_n_s_m", vehicle.linear_drag_n_s_m());
  const bool angular_drag =
      check.NonNegative("vehicle.angular_drag_n_m_s_rad", vehicle.angular_drag_n_m_s_rad());
  check.AboveUpTo("vehicle.collision_radius_m", vehicle.collision_radius_m(), 0.0, 10.0);
  const auto& position = vehicle.start_pose().position_m();
  check.InRange("vehicle.start_pose.position_m.x", position.x(), -kMaxWorldSize_m, kMaxWorldSize_m);
  check.InRange("vehicle.start_pose.position_m.y", position.y(), -kMaxWorldSize_m, kMaxWorldSize_m);
  if (check.Finite("vehicle.start_pose.position_m.z", position.z()) && position.z() < 0) {
    check.Add("vehicle.start_pose.position_m.z",
              absl::StrCat("must be >= 0 (on or above the ground), got ", Num(position.z())));
  } else if (position.z() > kMaxWorldSize_m) {
    check.InRange("vehicle.start_pose.position_m.z", position.z(), 0.0, kMaxWorldSize_m);
  }
  check.Finite("vehicle.start_pose.yaw_deg", vehicle.start_pose().yaw_deg());
  check.InRange("vehicle.start_pose.pitch_deg", vehicle.start_pose().pitch_deg(), -45.0, 45.0);
  const bool rate = check.AboveUpTo("vehicle.physics_rate_hz", vehicle.physics_rate_hz(), 0.0, 20000.0);
  const auto& wind = vehicle.wind().constant_velocity_m_s();
  check.InRange("vehicle.wind.constant_velocity_m_s.x", wind.x(), -kMaxWind_m_s, kMaxWind_m_s);
  check.InRange("vehicle.wind.constant_velocity_m_s.y", wind.y(), -kMaxWind_m_s, kMaxWind_m_s);
  check.InRange("vehicle.wind.constant_velocity_m_s.z", wind.z(), -kMaxWind_m_s, kMaxWind_m_s);
  check.InRange("vehicle.wind.gust_stddev_m_s", vehicle.wind().gust_stddev_m_s(), 0.0, 30.0);
  check.Positive("vehicle.wind.gust_time_constant_s", vehicle.wind().gust_time_constant_s());
  if (mass && ix && iy && iz && rate && linear_drag && angular_drag) CheckDragStability(check, vehicle);
  if (mass && tilt && thrust) CheckHover(check, vehicle);
}

void CheckCamera(Checker& check, const uavrecon::v1::CameraSpec& camera) {
  check.IntInRange("camera.width_px", camera.width_px(), kMinCameraSide_px, kMaxCameraSide_px);
  check.IntInRange("camera.height_px", camera.height_px(), kMinCameraSide_px, kMaxCameraSide_px);
  check.InRange("camera.horizontal_fov_deg", camera.horizontal_fov_deg(), 10.0, 160.0);
  check.AboveUpTo("camera.baseline_m", camera.baseline_m(), 0.0, 5.0);
  check.AboveUpTo("camera.frame_rate_hz", camera.frame_rate_hz(), 0.0, 1000.0);
  check.FiniteVector("camera.mount_offset_m", camera.mount_offset_m());
  check.InRange("camera.mount_pitch_deg", camera.mount_pitch_deg(), -90.0, 90.0);
  check.InRange("camera.noise_stddev_levels", camera.noise_stddev_levels(), 0.0, 64.0);
  check.IntInRange("camera.edge_samples_per_pixel", camera.edge_samples_per_pixel(), 1, 16);
}

void CheckSlam(Checker& check, const uavrecon::v1::SlamSpec& slam) {
  check.IntInRange("slam.num_features", slam.num_features(), kMinFeatures, 20000);
  check.IntInRange("slam.pyramid_levels", slam.pyramid_levels(), 1, 16);
  check.AboveUpTo("slam.pyramid_scale_factor", slam.pyramid_scale_factor(), 1.0, 2.0);
  const bool initial = check.IntInRange("slam.fast_threshold_initial", slam.fast_threshold_initial(), 1, 255);
  const bool min = check.IntInRange("slam.fast_threshold_min", slam.fast_threshold_min(), 1, 255);
  if (initial && min && slam.fast_threshold_min() > slam.fast_threshold_initial()) {
    check.Add("slam.fast_threshold_min",
              absl::StrCat("must be <= slam.fast_threshold_initial (", slam.fast_threshold_initial(),
                           "), got ", slam.fast_threshold_min()));
  }
  check.AboveUpTo("slam.max_depth_baselines", slam.max_depth_baselines(), 0.0, 1000.0);
  // Mapping always runs inside tracking, which keeps a mission's results deterministic
  // (docs/slam.md); the field stays so that older specs still load.
  if (slam.mapping_thread()) {
    check.Add("slam.mapping_thread",
              "must be false: local mapping runs inside tracking so that results are the same bytes on every run "
              "(docs/slam.md), got true");
  }
}

void CheckDense(Checker& check, const uavrecon::v1::DenseSpec& dense) {
  if (!dense.enabled()) return;
  const bool voxel = check.InRange("dense.voxel_size_m", dense.voxel_size_m(), 0.002, 0.5);
  if (check.InRange("dense.truncation_m", dense.truncation_m(), 0.004, 2.0) && voxel &&
      dense.truncation_m() < 2 * dense.voxel_size_m()) {
    check.Add("dense.truncation_m", absl::StrCat("must be at least 2 x dense.voxel_size_m (",
                                                 2 * dense.voxel_size_m(), "), got ", dense.truncation_m()));
  }
  const bool min = check.AboveUpTo("dense.min_depth_m", dense.min_depth_m(), 0.0, 100.0);
  if (check.AboveUpTo("dense.max_depth_m", dense.max_depth_m(), 0.0, 100.0) && min &&
      dense.max_depth_m() <= dense.min_depth_m()) {
    check.Add("dense.max_depth_m", absl::StrCat("must be above dense.min_depth_m (", dense.min_depth_m(),
                                                "), got ", dense.max_depth_m()));
  }
  if (check.IntInRange("dense.block_size_px", dense.block_size_px(), 5, 31) && dense.block_size_px() % 2 == 0) {
    check.Add("dense.block_size_px", absl::StrCat("must be odd, got ", dense.block_size_px()));
  }
  if (check.IntInRange("dense.num_disparities", dense.num_disparities(), 16, 256) &&
      dense.num_disparities() % 16 != 0) {
    check.Add("dense.num_disparities", absl::StrCat("must be a multiple of 16, got ", dense.num_disparities()));
  }
  check.IntInRange("dense.edge_margin_px", dense.edge_margin_px(), 0, 32);
  check.InRange("dense.metrics_period_s", dense.metrics_period_s(), 0.0, 3600.0);
}

// The most voxels a COVERAGE_NBV round's flat snapshot of the crop box may hold (one byte each;
// the default spec's is at most 1.1 million).
constexpr double kMaxCoverageSnapshotVoxels = 5e7;

// The most candidate views one COVERAGE_NBV round may score (the default spec has 738; each
// costs about 40 us on one core, bench/coverage_bench).
constexpr double kMaxCoverageCandidates = 50000;

void CheckCoverage(Checker& check, const uavrecon::v1::PlannerSpec& planner) {
  const uavrecon::v1::CoverageSpec& coverage = planner.coverage();
  check.InRange("planner.coverage.occupancy_resolution_m", coverage.occupancy_resolution_m(), 0.02, 1.0);
  check.IntInRange("planner.coverage.ray_pixel_step", coverage.ray_pixel_step(), 1, 64);
  check.AboveUpTo("planner.coverage.max_view_distance_m", coverage.max_view_distance_m(), 0.5, 100.0);
  check.AboveUpTo("planner.coverage.max_incidence_deg", coverage.max_incidence_deg(), 0.0, 90.0);
  check.InRange("planner.coverage.bearing_step_deg", coverage.bearing_step_deg(), 1.0, 180.0);
  check.InRange("planner.coverage.height_step_m", coverage.height_step_m(), 0.05, 50.0);
  if (coverage.pitches_deg().empty() || coverage.pitches_deg().size() > 16) {
    check.Add("planner.coverage.pitches_deg",
              absl::StrCat("must hold 1 to 16 pitches, got ", coverage.pitches_deg().size()));
  }
  for (int i = 0; i < coverage.pitches_deg().size(); ++i) {
    check.InRange(absl::StrCat("planner.coverage.pitches_deg[", i, "]"), coverage.pitches_deg(i), -45.0, 45.0);
  }
  if (coverage.views_from_above()) {
    check.AboveUpTo("planner.coverage.above_top_m", coverage.above_top_m(), 0.0, 50.0);
    check.InRange("planner.coverage.ring_offset_m", coverage.ring_offset_m(), 0.0, 50.0);
    check.AboveUpTo("planner.coverage.ring_pitch_deg", coverage.ring_pitch_deg(), 0.0, 45.0);
  }
  check.IntInRange("planner.coverage.max_views_per_tour", coverage.max_views_per_tour(), 1, 100);
  check.IntInRange("planner.coverage.min_gain_voxels", coverage.min_gain_voxels(), 1, 1000000);
  check.InRange("planner.coverage.cost_offset_s", coverage.cost_offset_s(), 0.1, 10000.0);
  check.IntInRange("planner.coverage.max_views_per_voxel", coverage.max_views_per_voxel(), 1, 1000);
  check.AboveUpTo("planner.coverage.standoff_m", coverage.standoff_m(), 0.0, 500.0);
  check.InRange("planner.coverage.min_close_view_share", coverage.min_close_view_share(), 0.0, 1.0);
  // The snapshot: the crop cylinder's square, from the ground to 1 m above the ring over the
  // highest top the crop box allows.
  const double crop_radius_m = planner.polar_radius_m() - planner.crop_box().radial_margin_m();
  if (coverage.occupancy_resolution_m() >= 0.02 && crop_radius_m > 0) {
    const double side = 2.0 * crop_radius_m / coverage.occupancy_resolution_m();
    const double voxels =
        side * side * (planner.crop_box().max_z_m() + coverage.above_top_m() + 1.0) / coverage.occupancy_resolution_m();
    if (voxels > kMaxCoverageSnapshotVoxels) {
      check.Add("planner.coverage.occupancy_resolution_m",
                absl::StrCat(Num(coverage.occupancy_resolution_m()), " m over the crop box (radius ", Num(crop_radius_m),
                             " m, up to ", Num(planner.crop_box().max_z_m()), " m) gives ", Num(voxels),
                             " voxels per planning snapshot, more than ", Num(kMaxCoverageSnapshotVoxels),
                             ": raise it or lower planner.crop_box.max_z_m"));
    }
  }
  // Candidates per round: bearings x heights x pitches. The views span initial_height_m to the
  // observed top plus nbv_z_offset_m, which the first flight bounds by the helix height and the
  // crop box bounds after it.
  if (coverage.bearing_step_deg() >= 1.0 && coverage.height_step_m() >= 0.05) {
    const double top_m = std::max(planner.initial_height_m() + planner.helix_height_m(), planner.crop_box().max_z_m()) +
                         std::max(planner.nbv_z_offset_m(), 0.0);
    const double candidates = std::ceil(360.0 / coverage.bearing_step_deg()) *
                              (std::floor(std::max(top_m - planner.initial_height_m(), 0.0) / coverage.height_step_m()) + 1) *
                              std::max(1, coverage.pitches_deg().size());
    if (candidates > kMaxCoverageCandidates) {
      check.Add("planner.coverage.height_step_m",
                absl::StrCat("with bearing_step_deg ", Num(coverage.bearing_step_deg()), ", ", coverage.pitches_deg().size(),
                             " pitches and views up to ", Num(top_m), " m gives ", Num(candidates),
                             " candidate views per round, more than ", Num(kMaxCoverageCandidates),
                             ": raise height_step_m or bearing_step_deg"));
    }
  }
}

void CheckExternal(Checker& check, const uavrecon::v1::ExternalPlannerSpec& external) {
  check.AboveUpTo("planner.external.connect_timeout_s", external.connect_timeout_s(), 0.0, 3600.0);
  check.AboveUpTo("planner.external.answer_timeout_s", external.answer_timeout_s(), 0.0, 3600.0);
  check.IntInRange("planner.external.max_map_points", external.max_map_points(), 0, 1000000);
  check.AboveUpTo("planner.external.min_standoff_m", external.min_standoff_m(), 0.0, 100.0);
  const bool min_z = check.InRange("planner.external.min_z_m", external.min_z_m(), 0.0, 500.0);
  const bool max_z = check.AboveUpTo("planner.external.max_z_m", external.max_z_m(), 0.0, 500.0);
  if (min_z && max_z && external.min_z_m() >= external.max_z_m()) {
    check.Add("planner.external.max_z_m", absl::StrCat("must exceed planner.external.min_z_m ", external.min_z_m(),
                                                       ", got ", external.max_z_m()));
  }
  check.AboveUpTo("planner.external.max_horizontal_distance_m", external.max_horizontal_distance_m(), 0.0, 1000.0);
  check.IntInRange("planner.external.max_views_per_answer", external.max_views_per_answer(), 1, 10000);
  check.InRange("planner.external.max_dwell_s", external.max_dwell_s(), 0.0, 3600.0);
  check.IntInRange("planner.external.min_observations", external.min_observations(), 1, 1000);
}

void CheckPlanner(Checker& check, const uavrecon::v1::PlannerSpec& planner) {
  check.EnumSet("planner.strategy", planner.strategy(), uavrecon::v1::PlannerStrategy_IsValid,
                [](int v) { return uavrecon::v1::PlannerStrategy_Name(v); });
  const bool radius = check.AboveUpTo("planner.polar_radius_m", planner.polar_radius_m(), 0.0, 500.0);
  check.AboveUpTo("planner.angular_velocity_rad_s", planner.angular_velocity_rad_s(), 0.0, 3.0);
  check.AboveUpTo("planner.vertical_velocity_m_s", planner.vertical_velocity_m_s(), 0.0, 5.0);
  check.InRange("planner.initial_height_m", planner.initial_height_m(), 0.0, 500.0);
  check.AboveUpTo("planner.helix_height_m", planner.helix_height_m(), 0.0, 500.0);
  check.AboveUpTo("planner.initial_helix_rotations", planner.initial_helix_rotations(), 0.0, 100.0);
  check.AboveUpTo("planner.baseline_helix_rotations", planner.baseline_helix_rotations(), 0.0, 100.0);
  check.AboveUpTo("planner.double_helix_rotations_per_leg", planner.double_helix_rotations_per_leg(), 0.0,
                  100.0);
  check.InRange("planner.helix_pitch_deg", planner.helix_pitch_deg(), -45.0, 45.0);
  check.AboveUpTo("planner.voxel_resolution_m", planner.voxel_resolution_m(), 0.0, 50.0);
  check.IntInRange("planner.nop_threshold", planner.nop_threshold(), 1, 1000000);
  check.InRange("planner.nbv_z_offset_m", planner.nbv_z_offset_m(), -10.0, 10.0);
  check.InRange("planner.nbv_pitch_deg", planner.nbv_pitch_deg(), -45.0, 45.0);
  check.IntInRange("planner.normal_neighbours", planner.normal_neighbours(), 3, 1000);
  const auto& crop = planner.crop_box();
  const bool margin = check.NonNegative("planner.crop_box.radial_margin_m", crop.radial_margin_m());
  const bool min_z = check.Finite("planner.crop_box.min_z_m", crop.min_z_m());
  const bool max_z = check.Finite("planner.crop_box.max_z_m", crop.max_z_m());
  if (min_z && max_z && crop.max_z_m() <= crop.min_z_m()) {
    check.Add("planner.crop_box.max_z_m", absl::StrCat("must be > planner.crop_box.min_z_m (",
                                                       Num(crop.min_z_m()), "), got ", Num(crop.max_z_m())));
  }
  if (margin && radius && crop.radial_margin_m() >= planner.polar_radius_m()) {
    check.Add("planner.crop_box.radial_margin_m",
              absl::StrCat("must be < planner.polar_radius_m (", Num(planner.polar_radius_m()), "), got ",
                           Num(crop.radial_margin_m())));
  }
  check.InRange("planner.dwell_time_s", planner.dwell_time_s(), 0.0, 600.0);
  check.AboveUpTo("planner.update_period_s", planner.update_period_s(), 0.0, 600.0);
  if (!uavrecon::v1::MapSource_IsValid(planner.map_source())) {
    check.Add("planner.map_source", absl::StrCat("must be SPARSE or DENSE, got ", planner.map_source()));
  }
  if (planner.map_source() == uavrecon::v1::DENSE) {
    check.AboveUpTo("planner.dense_map_period_s", planner.dense_map_period_s(), 0.0, 3600.0);
  }
  if (!uavrecon::v1::FirstFlight_IsValid(planner.first_flight())) {
    check.Add("planner.first_flight",
              absl::StrCat("must be THESIS_HELIX or SIZE_FREE, got ", planner.first_flight()));
  }
  if (planner.first_flight() == uavrecon::v1::SIZE_FREE) {
    check.AboveUpTo("planner.first_flight_top_margin_m", planner.first_flight_top_margin_m(), 0.0, 10.0);
  }
  const auto& termination = planner.termination();
  check.IntInRange("planner.termination.points_growth_threshold", termination.points_growth_threshold(), 0,
                   100000000);
  check.AboveUpTo("planner.termination.growth_window_s", termination.growth_window_s(), 0.0, 100000.0);
  check.Positive("planner.termination.max_mission_time_s", termination.max_mission_time_s());
  const auto& plus = planner.nbv_plus();
  check.IntInRange("planner.nbv_plus.max_visits_per_voxel", plus.max_visits_per_voxel(), 1, 1000);
  check.AboveUpTo("planner.nbv_plus.standoff_m", plus.standoff_m(), 0.0, 500.0);
  check.AboveUpTo("planner.nbv_plus.top_pitch_deg", plus.top_pitch_deg(), 0.0, 60.0);
  check.IntInRange("planner.nbv_plus.min_support_points", plus.min_support_points(), 0, 1000000);
  check.InRange("planner.nbv_plus.top_view_max_distance_m", plus.top_view_max_distance_m(), 0.0, 500.0);
  if (planner.strategy() == uavrecon::v1::COVERAGE_NBV) CheckCoverage(check, planner);
  if (planner.strategy() == uavrecon::v1::KNOWN_MODEL_COVERAGE) {
    CheckCoverage(check, planner);  // its candidate views' geometry
    const uavrecon::v1::KnownModelSpec& known = planner.known_model();
    check.AboveUpTo("planner.known_model.target_coverage", known.target_coverage(), 0.0, 1.0);
    check.IntInRange("planner.known_model.min_gain_samples", known.min_gain_samples(), 1, 1000000);
    check.IntInRange("planner.known_model.max_views", known.max_views(), 1, 1000);
    check.InRange("planner.known_model.first_tour_coverage", known.first_tour_coverage(), 0.0, 1.0);
    check.AboveUpTo("planner.known_model.max_slant_across_rows_deg", known.max_slant_across_rows_deg(), 0.0, 90.0);
  }
  if (planner.strategy() == uavrecon::v1::EXTERNAL) CheckExternal(check, planner.external());
}

}  // namespace uavrecon::spec::internal

namespace uavrecon::spec {

namespace {

// One section's rules as a status: the problems `check_section` finds, one per line.
template <typename Section>
absl::Status ValidateSection(void (*check_section)(internal::Checker&, const Section&), const Section& section) {
  std::vector<SpecProblem> problems;
  internal::Checker check(&problems);
  check_section(check, section);
  return internal::ProblemsToStatus(problems);
}

}  // namespace

absl::Status ValidateVehicleSpec(const uavrecon::v1::VehicleSpec& vehicle) {
  return ValidateSection(internal::CheckVehicle, vehicle);
}
absl::Status ValidateCameraSpec(const uavrecon::v1::CameraSpec& camera) {
  return ValidateSection(internal::CheckCamera, camera);
}
absl::Status ValidateSlamSpec(const uavrecon::v1::SlamSpec& slam) { return ValidateSection(internal::CheckSlam, slam); }
absl::Status ValidateDenseSpec(const uavrecon::v1::DenseSpec& dense) {
  return ValidateSection(internal::CheckDense, dense);
}
absl::Status ValidatePlannerSpec(const uavrecon::v1::PlannerSpec& planner) {
  return ValidateSection(internal::CheckPlanner, planner);
}

}  // namespace uavrecon::spec
