#include "sim/spec/advice.h"

#include <cmath>
#include <numbers>
#include <optional>

#include "absl/strings/str_format.h"

namespace uavrecon::spec {
namespace {

namespace v1 = ::uavrecon::v1;

// Half the thesis's standoff (polar radius 4 m around a 1 m cylinder, Table 5.3).
constexpr double kMinStandoff_m = 1.5;

struct Extent {
  double footprint_m = 0.0;
  double top_z_m = 0.0;
};

std::optional<Extent> ObjectExtent(const v1::MissionSpec& spec, const ValidationOptions& options) {
  const v1::ObjectSpec& object = spec.scene().object();
  Extent extent;
  switch (object.shape()) {
    case v1::CYLINDER: extent.top_z_m = object.cylinder().height_m(); break;
    case v1::CUBOID: extent.top_z_m = object.cuboid().height_m(); break;
    case v1::DOME: extent.top_z_m = object.dome().wall_height_m() + object.dome().radius_m(); break;
    case v1::MESH: {
      if (!options.inspect_mesh || object.mesh().path().empty()) return std::nullopt;
      auto facts = options.inspect_mesh(ResolveSpecPath(options.base_dir, object.mesh().path()), object.mesh());
      if (!facts.ok()) return std::nullopt;
      extent.footprint_m = facts->footprint_radius_m;
      extent.top_z_m = facts->top_z_m;
      break;
    }
    default: return std::nullopt;
  }
  if (object.shape() != v1::MESH) extent.footprint_m = AnalyticFootprintRadius_m(object);
  if (!(std::isfinite(extent.footprint_m) && std::isfinite(extent.top_z_m))) return std::nullopt;
  return extent;
}

// The camera's vertical half field of view (square pixels).
double VerticalHalfFov_rad(const v1::CameraSpec& camera) {
  const double half_h = camera.horizontal_fov_deg() * std::numbers::pi / 360.0;
  return std::atan(std::tan(half_h) * camera.height_px() / std::max(camera.width_px(), 1));
}

bool UsesThesisHelix(const v1::PlannerSpec& planner) {
  return planner.strategy() == v1::HELIX || planner.strategy() == v1::DOUBLE_HELIX ||
         planner.first_flight() != v1::SIZE_FREE;
}

}  // namespace

std::vector<SpecProblem> FindSpecWarnings(const v1::MissionSpec& spec, const ValidationOptions& options) {
  std::vector<SpecProblem> warnings;
  const std::optional<Extent> extent = ObjectExtent(spec, options);
  const v1::PlannerSpec& planner = spec.planner();
  const double half_fov_rad = VerticalHalfFov_rad(spec.camera());
  if (!extent.has_value() || !(half_fov_rad > 0 && half_fov_rad < 1.5)) return warnings;
  const double standoff_m = planner.polar_radius_m() - extent->footprint_m;
  const double close_depth_m = spec.slam().max_depth_baselines() * spec.camera().baseline_m();
  const double highest_z_m = planner.initial_height_m() + planner.helix_height_m();
  if (standoff_m > 0 && standoff_m < kMinStandoff_m) {
    warnings.push_back({"planner.polar_radius_m",
                        absl::StrFormat("planner.polar_radius_m: %.2f m leaves %.2f m between the vehicle's path and "
                                        "the object (footprint radius %.2f m), under half the thesis's 3 m: the view "
                                        "covers only %.2f m of the object's height and SLAM tracks on few points; "
                                        "raise planner.polar_radius_m to about %.2f m",
                                        planner.polar_radius_m(), standoff_m, extent->footprint_m,
                                        2.0 * standoff_m * std::tan(half_fov_rad), extent->footprint_m + 3.0)});
  } else if (standoff_m > close_depth_m) {
    warnings.push_back({"planner.polar_radius_m",
                        absl::StrFormat("planner.polar_radius_m: %.2f m puts the object (footprint radius %.2f m) "
                                        "%.2f m away, beyond SLAM's close stereo depth (%.2f m = "
                                        "slam.max_depth_baselines x camera.baseline_m), so its points fix the "
                                        "translation poorly; lower planner.polar_radius_m to about %.2f m",
                                        planner.polar_radius_m(), extent->footprint_m, standoff_m, close_depth_m,
                                        extent->footprint_m + 3.0)});
  }
  if (!(standoff_m > 0)) return warnings;  // the enclosure check has said it already
  // The size-free flight finds the top when it is within half the half field of view above
  // the camera (first_flight.h); so must the highest point of any first flight.
  const double seen_top_z_m = highest_z_m + standoff_m * std::tan(0.5 * half_fov_rad);
  if (extent->top_z_m > seen_top_z_m) {
    warnings.push_back({"planner.helix_height_m",
                        absl::StrFormat("planner.helix_height_m: the object's top (%.2f m) is above what the first "
                                        "flight sees well from its highest point (planner.initial_height_m + "
                                        "planner.helix_height_m = %.2f m, %.2f m from the object, up to %.2f m); "
                                        "raise planner.helix_height_m to at least %.2f m",
                                        extent->top_z_m, highest_z_m, standoff_m, seen_top_z_m,
                                        extent->top_z_m - standoff_m * std::tan(0.5 * half_fov_rad) -
                                            planner.initial_height_m())});
  }
  // The thesis's helix ends at its full height whatever the object: above the object's top
  // by more than the lower half of the view, the camera sees no object at all.
  const double lowest_seen_z_m = highest_z_m - standoff_m * std::tan(half_fov_rad + planner.helix_pitch_deg() *
                                                                                        std::numbers::pi / 180.0);
  if (UsesThesisHelix(planner) && lowest_seen_z_m > extent->top_z_m - 0.5) {
    warnings.push_back({"planner.helix_height_m",
                        absl::StrFormat("planner.helix_height_m: the %s helix ends at %.2f m, where the view "
                                        "(%.2f m from the object) reaches down only to %.2f m, above the object's "
                                        "top (%.2f m) less 0.5 m: SLAM sees sky and far ground there; lower "
                                        "planner.helix_height_m to about %.2f m%s",
                                        planner.strategy() == v1::HELIX || planner.strategy() == v1::DOUBLE_HELIX
                                            ? "baseline"
                                            : "thesis's initial",
                                        highest_z_m, standoff_m, lowest_seen_z_m, extent->top_z_m,
                                        std::max(extent->top_z_m + 0.5 - planner.initial_height_m(), 0.1),
                                        planner.strategy() == v1::HELIX || planner.strategy() == v1::DOUBLE_HELIX
                                            ? ""
                                            : ", or set planner.first_flight to SIZE_FREE")});
  }
  return warnings;
}

}  // namespace uavrecon::spec
