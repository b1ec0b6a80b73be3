#include "sim/spec/validate.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "sim/spec/defaults.h"

namespace uavrecon::spec {
namespace {

namespace fs = std::filesystem;
using uavrecon::v1::MissionSpec;

// Clearance kept between the vehicle's collision sphere and the object's footprint.
constexpr double kMinClearance_m = 0.5;
// Total rotor thrust along the vertical must exceed the weight by this factor, so the
// controller keeps authority for manoeuvres while hovering.
constexpr double kMinHoverThrustRatio = 1.25;

std::string Num(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "Infinity" : "-Infinity";
  return absl::StrFormat("%.10g", value);
}

class Checker {
 public:
  explicit Checker(std::vector<SpecProblem>* problems) : problems_(problems) {}

  void Add(const std::string& path, const std::string& sentence) {
    problems_->push_back({path, absl::StrCat(path, " ", sentence)});
  }

  // Each returns whether the value passed, so cross-field checks can skip broken inputs.
  bool Finite(const std::string& path, double value) {
    if (std::isfinite(value)) return true;
    Add(path, absl::StrCat("must be a finite number, got ", Num(value)));
    return false;
  }
  bool Positive(const std::string& path, double value) {
    if (!Finite(path, value)) return false;
    if (value > 0) return true;
    Add(path, absl::StrCat("must be > 0, got ", Num(value)));
    return false;
  }
  bool NonNegative(const std::string& path, double value) {
    if (!Finite(path, value)) return false;
    if (value >= 0) return true;
    Add(path, absl::StrCat("must be >= 0, got ", Num(value)));
    return false;
  }
  // Inclusive range.
  bool InRange(const std::string& path, double value, double low, double high) {
    if (!Finite(path, value)) return false;
    if (value >= low && value <= high) return true;
    Add(path, absl::StrCat("must be in [", Num(low), ", ", Num(high), "], got ", Num(value)));
    return false;
  }
  // Range open at the low end: (low, high].
  bool AboveUpTo(const std::string& path, double value, double low, double high) {
    if (!Finite(path, value)) return false;
    if (value > low && value <= high) return true;
    Add(path, absl::StrCat("must be in (", Num(low), ", ", Num(high), "], got ", Num(value)));
    return false;
  }
  bool IntInRange(const std::string& path, long long value, long long low, long long high) {
    if (value >= low && value <= high) return true;
    Add(path, absl::StrCat("must be in [", low, ", ", high, "], got ", value));
    return false;
  }
  bool FiniteVector(const std::string& path, const uavrecon::v1::Vector3& v) {
    const bool x = Finite(path + ".x", v.x());
    const bool y = Finite(path + ".y", v.y());
    const bool z = Finite(path + ".z", v.z());
    return x && y && z;
  }
  template <typename IsValidFn, typename NameFn>
  bool EnumSet(const std::string& path, int value, IsValidFn is_valid, NameFn name) {
    if (value != 0 && is_valid(value)) return true;
    if (value == 0) {
      Add(path, absl::StrCat("must be set, got ", name(value)));
    } else {
      Add(path, absl::StrCat("has no value numbered ", value));
    }
    return false;
  }

 private:
  std::vector<SpecProblem>* problems_;
};

std::string LowerExtension(const std::string& path) {
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

// Checks that `path` names an existing regular file with one of `extensions`.
bool CheckFile(Checker& check, const ValidationOptions& options, const std::string& field_path,
               const std::string& path, const std::vector<std::string>& extensions,
               const char* what) {
  if (path.empty()) {
    check.Add(field_path, absl::StrCat("must name a ", what, " file, got an empty path"));
    return false;
  }
  const std::string extension = LowerExtension(path);
  if (std::find(extensions.begin(), extensions.end(), extension) == extensions.end()) {
    check.Add(field_path, absl::StrCat("must end in ", absl::StrJoin(extensions, ", "), ", got \"",
                                       path, "\""));
    return false;
  }
  if (!options.check_files) return true;
  std::error_code error;
  const fs::path resolved = ResolveSpecPath(options.base_dir, path);
  if (!fs::exists(resolved, error)) {
    check.Add(field_path, absl::StrCat("names a file that does not exist: \"", path, "\""));
    return false;
  }
  if (!fs::is_regular_file(resolved, error)) {
    check.Add(field_path, absl::StrCat("names something that is not a file: \"", path, "\""));
    return false;
  }
  return true;
}

void CheckTexture(Checker& check, const ValidationOptions& options, const std::string& path,
                  const uavrecon::v1::TextureSpec& texture) {
  check.EnumSet(path + ".kind", texture.kind(), uavrecon::v1::TextureKind_IsValid,
                [](int v) { return uavrecon::v1::TextureKind_Name(v); });
  if (texture.kind() == uavrecon::v1::IMAGE) {
    CheckFile(check, options, path + ".image_path", texture.image_path(),
              {".png", ".jpg", ".jpeg"}, "PNG or JPEG image");
  }
  check.AboveUpTo(path + ".tile_size_m", texture.tile_size_m(), 0.0, 100.0);
}

// Checks the scene; returns the object's footprint radius, or a negative value when unknown.
double CheckScene(Checker& check, const ValidationOptions& options,
                  const uavrecon::v1::SceneSpec& scene) {
  const auto& object = scene.object();
  double footprint_m = -1.0;
  const bool shape_ok =
      check.EnumSet("scene.object.shape", object.shape(), uavrecon::v1::ObjectShape_IsValid,
                    [](int v) { return uavrecon::v1::ObjectShape_Name(v); });
  if (shape_ok) {
    switch (object.shape()) {
      case uavrecon::v1::CYLINDER: {
        const bool r = check.AboveUpTo("scene.object.cylinder.radius_m",
                                       object.cylinder().radius_m(), 0.0, 100.0);
        const bool h = check.AboveUpTo("scene.object.cylinder.height_m",
                                       object.cylinder().height_m(), 0.0, 200.0);
        if (r && h) footprint_m = AnalyticFootprintRadius_m(object);
        break;
      }
      case uavrecon::v1::CUBOID: {
        const bool x = check.AboveUpTo("scene.object.cuboid.size_x_m", object.cuboid().size_x_m(),
                                       0.0, 200.0);
        const bool y = check.AboveUpTo("scene.object.cuboid.size_y_m", object.cuboid().size_y_m(),
                                       0.0, 200.0);
        const bool h = check.AboveUpTo("scene.object.cuboid.height_m", object.cuboid().height_m(),
                                       0.0, 200.0);
        check.Finite("scene.object.cuboid.yaw_deg", object.cuboid().yaw_deg());
        if (x && y && h) footprint_m = AnalyticFootprintRadius_m(object);
        break;
      }
      case uavrecon::v1::DOME: {
        const bool r =
            check.AboveUpTo("scene.object.dome.radius_m", object.dome().radius_m(), 0.0, 100.0);
        const bool h = check.InRange("scene.object.dome.wall_height_m",
                                     object.dome().wall_height_m(), 0.0, 200.0);
        if (r && h) footprint_m = AnalyticFootprintRadius_m(object);
        break;
      }
      case uavrecon::v1::MESH: {
        const auto& mesh = object.mesh();
        const bool scale = check.AboveUpTo("scene.object.mesh.scale", mesh.scale(), 0.0, 1e6);
        const bool pose = check.FiniteVector("scene.object.mesh.position_m", mesh.position_m()) &
                          check.Finite("scene.object.mesh.roll_deg", mesh.roll_deg()) &
                          check.Finite("scene.object.mesh.pitch_deg", mesh.pitch_deg()) &
                          check.Finite("scene.object.mesh.yaw_deg", mesh.yaw_deg());
        const bool file = CheckFile(check, options, "scene.object.mesh.path", mesh.path(),
                                    {".obj", ".ply", ".stl"}, "OBJ, PLY or STL mesh");
        if (file && scale && pose && options.check_files && options.inspect_mesh) {
          auto facts = options.inspect_mesh(ResolveSpecPath(options.base_dir, mesh.path()), mesh);
          if (!facts.ok()) {
            check.Add("scene.object.mesh.path",
                      absl::StrCat("cannot be loaded: ", facts.status().message()));
          } else {
            footprint_m = facts->footprint_radius_m;
          }
        }
        break;
      }
      default:
        break;
    }
  }

  CheckTexture(check, options, "scene.texture", scene.texture());
  if (scene.ground().enabled()) {
    CheckTexture(check, options, "scene.ground.texture", scene.ground().texture());
    check.AboveUpTo("scene.ground.size_m", scene.ground().size_m(), 0.0, 10000.0);
  }
  const auto& light = scene.light();
  check.Finite("scene.light.azimuth_deg", light.azimuth_deg());
  check.AboveUpTo("scene.light.elevation_deg", light.elevation_deg(), 0.0, 90.0);
  check.InRange("scene.light.ambient", light.ambient(), 0.0, 1.0);
  check.InRange("scene.light.sky_brightness", light.sky_brightness(), 0.0, 1.0);
  return footprint_m;
}

void CheckVehicle(Checker& check, const uavrecon::v1::VehicleSpec& vehicle) {
  const bool mass = check.AboveUpTo("vehicle.mass_kg", vehicle.mass_kg(), 0.0, 1000.0);
  check.Positive("vehicle.inertia_kg_m2.x", vehicle.inertia_kg_m2().x());
  check.Positive("vehicle.inertia_kg_m2.y", vehicle.inertia_kg_m2().y());
  check.Positive("vehicle.inertia_kg_m2.z", vehicle.inertia_kg_m2().z());
  check.AboveUpTo("vehicle.arm_length_m", vehicle.arm_length_m(), 0.0, 10.0);
  const bool tilt = check.InRange("vehicle.rotor_tilt_deg", vehicle.rotor_tilt_deg(), 0.0, 60.0);
  const bool thrust = check.Positive("vehicle.max_rotor_thrust_n", vehicle.max_rotor_thrust_n());
  check.InRange("vehicle.rotor_time_constant_s", vehicle.rotor_time_constant_s(), 0.0, 1.0);
  check.NonNegative("vehicle.rotor_drag_torque_m", vehicle.rotor_drag_torque_m());
  check.NonNegative("vehicle.linear_drag_n_s_m", vehicle.linear_drag_n_s_m());
  check.NonNegative("vehicle.angular_drag_n_m_s_rad", vehicle.angular_drag_n_m_s_rad());
  check.AboveUpTo("vehicle.collision_radius_m", vehicle.collision_radius_m(), 0.0, 10.0);
  check.FiniteVector("vehicle.start_pose.position_m", vehicle.start_pose().position_m());
  if (std::isfinite(vehicle.start_pose().position_m().z()) &&
      vehicle.start_pose().position_m().z() < 0) {
    check.Add("vehicle.start_pose.position_m.z",
              absl::StrCat("must be >= 0 (on or above the ground), got ",
                           Num(vehicle.start_pose().position_m().z())));
  }
  check.Finite("vehicle.start_pose.yaw_deg", vehicle.start_pose().yaw_deg());
  check.InRange("vehicle.start_pose.pitch_deg", vehicle.start_pose().pitch_deg(), -45.0, 45.0);
  check.AboveUpTo("vehicle.physics_rate_hz", vehicle.physics_rate_hz(), 0.0, 20000.0);
  check.FiniteVector("vehicle.wind.constant_velocity_m_s",
                     vehicle.wind().constant_velocity_m_s());
  check.InRange("vehicle.wind.gust_stddev_m_s", vehicle.wind().gust_stddev_m_s(), 0.0, 30.0);
  check.Positive("vehicle.wind.gust_time_constant_s", vehicle.wind().gust_time_constant_s());

  if (mass && tilt && thrust) {
    const double tilt_rad = vehicle.rotor_tilt_deg() * std::numbers::pi / 180.0;
    const double vertical_thrust_n = 6.0 * vehicle.max_rotor_thrust_n() * std::cos(tilt_rad);
    const double needed_n = kMinHoverThrustRatio * vehicle.mass_kg() * kGravity_m_s2;
    if (vertical_thrust_n < needed_n) {
      check.Add("vehicle.max_rotor_thrust_n",
                absl::StrCat("is too low to hover with margin: six rotors at ",
                             Num(vehicle.rotor_tilt_deg()), " deg tilt give ",
                             Num(vertical_thrust_n), " N upward, need at least ", Num(needed_n),
                             " N (", Num(kMinHoverThrustRatio), " x weight); got ",
                             Num(vehicle.max_rotor_thrust_n())));
    }
  }
}

void CheckCamera(Checker& check, const uavrecon::v1::CameraSpec& camera, double physics_rate_hz) {
  check.IntInRange("camera.width_px", camera.width_px(), 16, 4096);
  check.IntInRange("camera.height_px", camera.height_px(), 16, 4096);
  check.InRange("camera.horizontal_fov_deg", camera.horizontal_fov_deg(), 10.0, 160.0);
  check.AboveUpTo("camera.baseline_m", camera.baseline_m(), 0.0, 5.0);
  const bool rate = check.AboveUpTo("camera.frame_rate_hz", camera.frame_rate_hz(), 0.0, 1000.0);
  check.FiniteVector("camera.mount_offset_m", camera.mount_offset_m());
  check.InRange("camera.mount_pitch_deg", camera.mount_pitch_deg(), -90.0, 90.0);
  check.InRange("camera.noise_stddev_levels", camera.noise_stddev_levels(), 0.0, 64.0);
  check.IntInRange("camera.edge_samples_per_pixel", camera.edge_samples_per_pixel(), 1, 16);
  if (rate && std::isfinite(physics_rate_hz) && physics_rate_hz > 0) {
    const double ratio = physics_rate_hz / camera.frame_rate_hz();
    if (ratio < 1.0 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
      check.Add("camera.frame_rate_hz",
                absl::StrCat("must divide vehicle.physics_rate_hz (", Num(physics_rate_hz),
                             ") into a whole number of steps, got ", Num(camera.frame_rate_hz())));
    }
  }
}

void CheckSlam(Checker& check, const uavrecon::v1::SlamSpec& slam) {
  check.IntInRange("slam.num_features", slam.num_features(), 50, 20000);
  check.IntInRange("slam.pyramid_levels", slam.pyramid_levels(), 1, 16);
  check.AboveUpTo("slam.pyramid_scale_factor", slam.pyramid_scale_factor(), 1.0, 2.0);
  const bool initial =
      check.IntInRange("slam.fast_threshold_initial", slam.fast_threshold_initial(), 1, 255);
  const bool min = check.IntInRange("slam.fast_threshold_min", slam.fast_threshold_min(), 1, 255);
  if (initial && min && slam.fast_threshold_min() > slam.fast_threshold_initial()) {
    check.Add("slam.fast_threshold_min",
              absl::StrCat("must be <= slam.fast_threshold_initial (",
                           slam.fast_threshold_initial(), "), got ", slam.fast_threshold_min()));
  }
  check.AboveUpTo("slam.max_depth_baselines", slam.max_depth_baselines(), 0.0, 1000.0);
}

void CheckPlanner(Checker& check, const uavrecon::v1::PlannerSpec& planner, double footprint_m,
                  const uavrecon::v1::VehicleSpec& vehicle) {
  check.EnumSet("planner.strategy", planner.strategy(), uavrecon::v1::PlannerStrategy_IsValid,
                [](int v) { return uavrecon::v1::PlannerStrategy_Name(v); });
  const bool radius = check.AboveUpTo("planner.polar_radius_m", planner.polar_radius_m(), 0.0, 500.0);
  check.AboveUpTo("planner.angular_velocity_rad_s", planner.angular_velocity_rad_s(), 0.0, 3.0);
  check.AboveUpTo("planner.vertical_velocity_m_s", planner.vertical_velocity_m_s(), 0.0, 5.0);
  check.InRange("planner.initial_height_m", planner.initial_height_m(), 0.0, 500.0);
  check.AboveUpTo("planner.helix_height_m", planner.helix_height_m(), 0.0, 500.0);
  check.AboveUpTo("planner.initial_helix_rotations", planner.initial_helix_rotations(), 0.0, 100.0);
  check.AboveUpTo("planner.baseline_helix_rotations", planner.baseline_helix_rotations(), 0.0,
                  100.0);
  check.AboveUpTo("planner.double_helix_rotations_per_leg",
                  planner.double_helix_rotations_per_leg(), 0.0, 100.0);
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
    check.Add("planner.crop_box.max_z_m",
              absl::StrCat("must be > planner.crop_box.min_z_m (", Num(crop.min_z_m()), "), got ",
                           Num(crop.max_z_m())));
  }
  if (margin && radius && crop.radial_margin_m() >= planner.polar_radius_m()) {
    check.Add("planner.crop_box.radial_margin_m",
              absl::StrCat("must be < planner.polar_radius_m (", Num(planner.polar_radius_m()),
                           "), got ", Num(crop.radial_margin_m())));
  }
  check.InRange("planner.dwell_time_s", planner.dwell_time_s(), 0.0, 600.0);
  check.AboveUpTo("planner.update_period_s", planner.update_period_s(), 0.0, 600.0);
  const auto& termination = planner.termination();
  check.IntInRange("planner.termination.points_growth_threshold",
                   termination.points_growth_threshold(), 0, 100000000);
  check.AboveUpTo("planner.termination.growth_window_s", termination.growth_window_s(), 0.0,
                  100000.0);
  check.Positive("planner.termination.max_mission_time_s", termination.max_mission_time_s());
  const auto& plus = planner.nbv_plus();
  check.IntInRange("planner.nbv_plus.max_visits_per_voxel", plus.max_visits_per_voxel(), 1, 1000);
  check.AboveUpTo("planner.nbv_plus.standoff_m", plus.standoff_m(), 0.0, 500.0);
  check.InRange("planner.nbv_plus.top_pitch_deg", plus.top_pitch_deg(), 0.0, 60.0);

  // Thesis 3.1: the polar cylinder must enclose the object, with room for the vehicle.
  const double vehicle_radius_m = vehicle.collision_radius_m();
  if (radius && footprint_m >= 0 && std::isfinite(vehicle_radius_m) && vehicle_radius_m > 0) {
    const double needed_m = footprint_m + vehicle_radius_m + kMinClearance_m;
    if (planner.polar_radius_m() < needed_m) {
      check.Add("planner.polar_radius_m",
                absl::StrCat("must leave ", Num(kMinClearance_m), " m between the vehicle (radius ",
                             Num(vehicle_radius_m), " m) and the object (footprint radius ",
                             Num(footprint_m), " m): need >= ", Num(needed_m), ", got ",
                             Num(planner.polar_radius_m())));
    }
    const auto& start = vehicle.start_pose().position_m();
    const double start_radius_m = std::hypot(start.x(), start.y());
    if (std::isfinite(start_radius_m) && start_radius_m < footprint_m + vehicle_radius_m) {
      check.Add("vehicle.start_pose.position_m",
                absl::StrCat("must be outside the object: ", Num(start_radius_m),
                             " m from its axis, need >= ", Num(footprint_m + vehicle_radius_m)));
    }
  }
}

void CheckEval(Checker& check, const ValidationOptions& options,
               const uavrecon::v1::EvalSpec& eval) {
  check.AboveUpTo("eval.recall_threshold_m", eval.recall_threshold_m(), 0.0, 10.0);
  check.AboveUpTo("eval.precision_threshold_m", eval.precision_threshold_m(), 0.0, 10.0);
  check.AboveUpTo("eval.ground_truth_density_per_m2", eval.ground_truth_density_per_m2(), 0.0,
                  100000.0);
  check.AboveUpTo("eval.icp_max_correspondence_m", eval.icp_max_correspondence_m(), 0.0, 10.0);
  if (!eval.reference_cloud_path().empty()) {
    CheckFile(check, options, "eval.reference_cloud_path", eval.reference_cloud_path(), {".ply"},
              "PLY cloud");
  }
  check.AboveUpTo("eval.metrics_period_s", eval.metrics_period_s(), 0.0, 3600.0);
}

void CheckLimits(Checker& check, const uavrecon::v1::LimitsSpec& limits) {
  check.AboveUpTo("limits.max_sim_time_s", limits.max_sim_time_s(), 0.0, 1e6);
  check.AboveUpTo("limits.max_wall_time_s", limits.max_wall_time_s(), 0.0, 1e6);
  check.AboveUpTo("limits.max_slam_lost_s", limits.max_slam_lost_s(), 0.0, 1e6);
}

}  // namespace

double AnalyticFootprintRadius_m(const uavrecon::v1::ObjectSpec& object) {
  switch (object.shape()) {
    case uavrecon::v1::CYLINDER:
      return object.cylinder().radius_m();
    case uavrecon::v1::CUBOID:
      return 0.5 * std::hypot(object.cuboid().size_x_m(), object.cuboid().size_y_m());
    case uavrecon::v1::DOME:
      return object.dome().radius_m();
    default:
      return 0.0;
  }
}

fs::path ResolveSpecPath(const fs::path& base_dir, const std::string& path) {
  const fs::path file(path);
  if (file.is_absolute() || base_dir.empty()) return file;
  return base_dir / file;
}

std::vector<SpecProblem> FindSpecProblems(const MissionSpec& spec,
                                          const ValidationOptions& options) {
  std::vector<SpecProblem> problems;
  Checker check(&problems);
  if (spec.display_name().size() > 256) {
    check.Add("display_name",
              absl::StrCat("must be at most 256 bytes, got ", spec.display_name().size()));
  }
  const double footprint_m = CheckScene(check, options, spec.scene());
  CheckVehicle(check, spec.vehicle());
  CheckCamera(check, spec.camera(), spec.vehicle().physics_rate_hz());
  CheckSlam(check, spec.slam());
  CheckPlanner(check, spec.planner(), footprint_m, spec.vehicle());
  CheckEval(check, options, spec.eval());
  CheckLimits(check, spec.limits());
  return problems;
}

absl::Status ValidateMissionSpec(const MissionSpec& spec, const ValidationOptions& options) {
  const std::vector<SpecProblem> problems = FindSpecProblems(spec, options);
  if (problems.empty()) return absl::OkStatus();
  std::vector<std::string> lines;
  lines.reserve(problems.size());
  for (const SpecProblem& problem : problems) lines.push_back(problem.message);
  return absl::InvalidArgumentError(absl::StrJoin(lines, "\n"));
}

}  // namespace uavrecon::spec
