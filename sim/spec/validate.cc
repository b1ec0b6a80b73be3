#include "sim/spec/validate.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "sim/spec/checker.h"
#include "sim/spec/defaults.h"

namespace uavrecon::spec {
namespace {

using internal::Checker;
using internal::Num;

namespace fs = std::filesystem;
using uavrecon::v1::MissionSpec;

// Clearance kept between the vehicle's collision sphere and the object's footprint.
constexpr double kMinClearance_m = 0.5;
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

// What the scene check learnt of the object; negative values are unknown.
struct ObjectFacts {
  double footprint_m = -1.0;
  double surface_area_m2 = -1.0;
};

// Checks the scene; returns the object's footprint radius and surface area where known.
ObjectFacts CheckScene(Checker& check, const ValidationOptions& options,
                       const uavrecon::v1::SceneSpec& scene) {
  const auto& object = scene.object();
  double footprint_m = -1.0;
  double area_m2 = AnalyticSurfaceArea_m2(object);  // a mesh's comes from its file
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
            area_m2 = facts->surface_area_m2;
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
  ObjectFacts facts;
  facts.footprint_m = footprint_m;
  facts.surface_area_m2 = footprint_m < 0 ? -1.0 : area_m2;
  return facts;
}

// Cross-section rules: the camera period is a whole number of physics steps; the polar
// cylinder encloses the object with room for the vehicle (thesis 3.1), and the vehicle starts
// outside the object.
void CheckCameraRate(Checker& check, const uavrecon::v1::CameraSpec& camera, double physics_rate_hz) {
  if (!(camera.frame_rate_hz() > 0) || !std::isfinite(camera.frame_rate_hz())) return;
  if (!std::isfinite(physics_rate_hz) || physics_rate_hz <= 0) return;
  const double ratio = physics_rate_hz / camera.frame_rate_hz();
  if (ratio < 1.0 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    check.Add("camera.frame_rate_hz",
              absl::StrCat("must divide vehicle.physics_rate_hz (", Num(physics_rate_hz),
                           ") into a whole number of steps, got ", Num(camera.frame_rate_hz())));
  }
}

void CheckEnclosure(Checker& check, const uavrecon::v1::PlannerSpec& planner, double footprint_m,
                    const uavrecon::v1::VehicleSpec& vehicle) {
  const double vehicle_radius_m = vehicle.collision_radius_m();
  const double radius_m = planner.polar_radius_m();
  if (footprint_m < 0 || !std::isfinite(vehicle_radius_m) || vehicle_radius_m <= 0) return;
  if (!std::isfinite(radius_m) || radius_m <= 0) return;
  const double needed_m = footprint_m + vehicle_radius_m + kMinClearance_m;
  if (radius_m < needed_m) {
    check.Add("planner.polar_radius_m",
              absl::StrCat("must leave ", Num(kMinClearance_m), " m between the vehicle (radius ",
                           Num(vehicle_radius_m), " m) and the object (footprint radius ", Num(footprint_m),
                           " m): need >= ", Num(needed_m), ", got ", Num(radius_m)));
  }
  const auto& start = vehicle.start_pose().position_m();
  const double start_radius_m = std::hypot(start.x(), start.y());
  if (std::isfinite(start_radius_m) && start_radius_m < footprint_m + vehicle_radius_m) {
    check.Add("vehicle.start_pose.position_m",
              absl::StrCat("must be outside the object: ", Num(start_radius_m), " m from its axis, need >= ",
                           Num(footprint_m + vehicle_radius_m)));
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

using internal::CheckCamera;
using internal::CheckPlanner;
using internal::CheckSlam;
using internal::CheckDense;
using internal::CheckVehicle;

std::vector<SpecProblem> FindSpecProblems(const MissionSpec& spec,
                                          const ValidationOptions& options) {
  std::vector<SpecProblem> problems;
  Checker check(&problems);
  if (spec.display_name().size() > 256) {
    check.Add("display_name",
              absl::StrCat("must be at most 256 bytes, got ", spec.display_name().size()));
  }
  const ObjectFacts object = CheckScene(check, options, spec.scene());
  CheckVehicle(check, spec.vehicle());
  CheckCamera(check, spec.camera());
  CheckCameraRate(check, spec.camera(), spec.vehicle().physics_rate_hz());
  CheckSlam(check, spec.slam());
  CheckDense(check, spec.dense());
  CheckPlanner(check, spec.planner());
  CheckEnclosure(check, spec.planner(), object.footprint_m, spec.vehicle());
  if (spec.planner().map_source() == uavrecon::v1::DENSE && !spec.dense().enabled()) {
    check.Add("planner.map_source", "DENSE needs the dense model: dense.enabled is false");
  }
  // Only for a camera whose own sides are valid (else camera.width_px or height_px is named).
  const int camera_side_px = std::min(spec.camera().width_px(), spec.camera().height_px());
  if (spec.dense().enabled() && camera_side_px >= internal::kMinCameraSide_px &&
      spec.dense().block_size_px() >= camera_side_px) {
    check.Add("dense.block_size_px", absl::StrCat("must be smaller than the camera's ", spec.camera().width_px(), " x ",
                                                  spec.camera().height_px(), " px, got ", spec.dense().block_size_px()));
  }
  if (spec.planner().strategy() == uavrecon::v1::COVERAGE_NBV && !spec.dense().enabled()) {
    check.Add("planner.strategy", "COVERAGE_NBV plans on the dense model's depth maps: dense.enabled is false");
  }
  if (spec.planner().strategy() == uavrecon::v1::KNOWN_MODEL_COVERAGE && !spec.dense().enabled()) {
    check.Add("planner.strategy", "KNOWN_MODEL_COVERAGE is scored on the dense model: dense.enabled is false");
  }
  if (spec.planner().strategy() == uavrecon::v1::EXTERNAL &&
      !(spec.planner().external().min_standoff_m() > spec.vehicle().collision_radius_m())) {
    check.Add("planner.external.min_standoff_m",
              absl::StrCat("must exceed vehicle.collision_radius_m ", Num(spec.vehicle().collision_radius_m()),
                           ", got ", Num(spec.planner().external().min_standoff_m())));
  }
  CheckEval(check, options, spec.eval());
  CheckLimits(check, spec.limits());
  // Costs are products of fields: only worth estimating once every field is in range.
  if (problems.empty()) internal::CheckCost(check, spec, object.surface_area_m2, options.cost_limits);
  return problems;
}

absl::Status ValidateMissionSpec(const MissionSpec& spec, const ValidationOptions& options) {
  return internal::ProblemsToStatus(FindSpecProblems(spec, options));
}

namespace internal {

absl::Status ProblemsToStatus(const std::vector<SpecProblem>& problems) {
  if (problems.empty()) return absl::OkStatus();
  std::vector<std::string> lines;
  lines.reserve(problems.size());
  for (const SpecProblem& problem : problems) lines.push_back(problem.message);
  return absl::InvalidArgumentError(absl::StrJoin(lines, "\n"));
}

}  // namespace internal

}  // namespace uavrecon::spec
