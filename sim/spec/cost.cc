#include "sim/spec/cost.h"

#include <cmath>

#include "sim/spec/checker.h"

namespace uavrecon::spec {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

double AnalyticSurfaceArea_m2(const uavrecon::v1::ObjectSpec& object) {
  switch (object.shape()) {
    case uavrecon::v1::CYLINDER: {
      const double r = object.cylinder().radius_m(), h = object.cylinder().height_m();
      return 2 * kPi * r * h + kPi * r * r;  // wall and top
    }
    case uavrecon::v1::CUBOID: {
      const auto& c = object.cuboid();
      return 2 * (c.size_x_m() + c.size_y_m()) * c.height_m() + c.size_x_m() * c.size_y_m();
    }
    case uavrecon::v1::DOME: {
      const double r = object.dome().radius_m();
      return 2 * kPi * r * object.dome().wall_height_m() + 2 * kPi * r * r;  // wall and hemisphere
    }
    default:
      return -1;
  }
}

MissionCost EstimateMissionCost(const uavrecon::v1::MissionSpec& spec, double surface_area_m2) {
  MissionCost cost;
  cost.surface_area_m2 = surface_area_m2;
  if (surface_area_m2 >= 0) cost.ground_truth_samples = surface_area_m2 * spec.eval().ground_truth_density_per_m2();
  const double sim_time_s = spec.limits().max_sim_time_s();
  cost.camera_frames = sim_time_s * spec.camera().frame_rate_hz();
  cost.rays_per_frame = 2.0 * spec.camera().width_px() * spec.camera().height_px() *
                        spec.camera().edge_samples_per_pixel();
  cost.physics_steps = sim_time_s * spec.vehicle().physics_rate_hz();
  return cost;
}

namespace internal {

void CheckCost(Checker& check, const uavrecon::v1::MissionSpec& spec, double surface_area_m2,
               const CostLimits& limits) {
  const MissionCost cost = EstimateMissionCost(spec, surface_area_m2);
  if (cost.ground_truth_samples > limits.max_ground_truth_samples) {
    check.Add("eval.ground_truth_density_per_m2",
              absl::StrCat("of ", Num(spec.eval().ground_truth_density_per_m2()), " per m^2 over the object's ",
                           Num(cost.surface_area_m2), " m^2 is ", Num(cost.ground_truth_samples),
                           " ground-truth samples, more than the limit of ", Num(limits.max_ground_truth_samples),
                           ": lower the density or the object's size"));
  }
  if (cost.camera_frames > limits.max_camera_frames) {
    check.Add("limits.max_sim_time_s",
              absl::StrCat("of ", Num(spec.limits().max_sim_time_s()), " s at camera.frame_rate_hz ",
                           Num(spec.camera().frame_rate_hz()), " is ", Num(cost.camera_frames),
                           " camera frames, more than the limit of ", Num(limits.max_camera_frames)));
  }
  if (cost.rays_per_frame > limits.max_rays_per_frame) {
    check.Add("camera.width_px",
              absl::StrCat("x height_px of ", spec.camera().width_px(), " x ", spec.camera().height_px(), " px with ",
                           spec.camera().edge_samples_per_pixel(), " edge samples per pixel is up to ",
                           Num(cost.rays_per_frame), " rays per stereo frame, more than the limit of ",
                           Num(limits.max_rays_per_frame)));
  }
  if (cost.physics_steps > limits.max_physics_steps) {
    check.Add("limits.max_sim_time_s",
              absl::StrCat("of ", Num(spec.limits().max_sim_time_s()), " s at vehicle.physics_rate_hz ",
                           Num(spec.vehicle().physics_rate_hz()), " is ", Num(cost.physics_steps),
                           " physics steps, more than the limit of ", Num(limits.max_physics_steps)));
  }
}

}  // namespace internal
}  // namespace uavrecon::spec
