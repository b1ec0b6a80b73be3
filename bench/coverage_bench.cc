// COVERAGE_NBV's cost (issue 19, docs/planner.md): the occupancy map and one planning round on
// what the reference mission's first flight leaves, from rendered 640x480 stereo pairs of the
// reference cylinder with StereoBM depth (as the mission fuses them): a one-rotation helix 4 m
// from the axis climbing 0.5 -> 5.0 m (36 keyframes) and the go-around at 5.15 m pitched 20 deg
// down (18 keyframes), true poses. Run on one core: taskset -c 0 build/bench/coverage_bench
// BM_OccupancyInsert: one keyframe's depth cast into the map (80 x 60 rays).
// BM_CoverageRound: what PlanCoverageTour does per round: snapshot of the crop box, surface
// frontier, the default spec's 720 cylinder and 18 ring candidates scored, greedy selection.
// Target (issue 19): a planner update at most 50 ms on one core.
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include <benchmark/benchmark.h>

#include "sim/camera/renderer.h"
#include "sim/dense/dense_mapper.h"
#include "sim/dense/stereo_depth.h"
#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"
#include "sim/occupancy/frontier.h"
#include "sim/occupancy/occupancy_map.h"
#include "sim/occupancy/view_gain.h"
#include "sim/planner/coverage_views.h"
#include "sim/planner/planner_spec.h"
#include "sim/spec/defaults.h"
#include "sim/world/scene.h"

namespace uavrecon::planner {
namespace {

struct FirstFlight {
  PlannerCamera camera;
  std::vector<cv::Mat> depth_m;
  std::vector<Eigen::Isometry3d> T_world_camera;
};

Eigen::Isometry3d BodyPose(double angle_rad, double z_m, double pitch_rad) {
  const Eigen::Vector3d p(4 * std::cos(angle_rad), 4 * std::sin(angle_rad), z_m);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p;
  T.linear() = geometry::BodyRotationFromYawPitch(geometry::YawFacingAxis(p), pitch_rad);
  return T;
}

const FirstFlight& ReferenceFirstFlight() {
  static const FirstFlight* flight = [] {
    auto* f = new FirstFlight;
    const auto spec = spec::DefaultMissionSpec();
    auto scene = world::Scene::Create(spec.scene(), spec.seed());
    auto renderer = camera::StereoRenderer::Create(spec.camera(), scene->get(), spec.seed());
    f->camera.model = (*renderer)->intrinsics();
    f->camera.T_body_camera = (*renderer)->T_body_camera();
    const dense::StereoDepthOptions depth_options = dense::StereoDepthOptionsFromSpec(spec.dense());
    std::vector<Eigen::Isometry3d> poses;
    for (int i = 0; i < 36; ++i) poses.push_back(BodyPose(2 * std::numbers::pi * i / 36, 0.5 + 4.5 * i / 36, 0.0));
    for (int i = 0; i < 18; ++i) poses.push_back(BodyPose(2 * std::numbers::pi * i / 18, 5.15, geometry::DegToRad(20)));
    camera::StereoFrame frame;
    for (size_t i = 0; i < poses.size(); ++i) {
      (*renderer)->RenderStereo(poses[i], i / 10.0, static_cast<int>(i), false, &frame);
      f->depth_m.push_back(*dense::DepthFromStereo(frame.left, frame.right, f->camera.model, depth_options));
      f->T_world_camera.push_back(poses[i] * (*renderer)->T_body_camera());
    }
    return f;
  }();
  return *flight;
}

std::unique_ptr<occupancy::OccupancyMap> MapOfTheFirstFlight() {
  const FirstFlight& f = ReferenceFirstFlight();
  auto map = occupancy::OccupancyMap::Create({}, f.camera.model);
  for (size_t i = 0; i < f.depth_m.size(); ++i) (void)(*map)->InsertDepth(f.depth_m[i], f.T_world_camera[i]);
  return std::move(*map);
}

void BM_OccupancyInsert(benchmark::State& state) {
  const FirstFlight& f = ReferenceFirstFlight();
  auto map = MapOfTheFirstFlight();
  size_t i = 0;
  for (auto _ : state) {
    (void)map->InsertDepth(f.depth_m[i], f.T_world_camera[i]);
    i = (i + 1) % f.depth_m.size();
  }
  state.counters["octree_leaves"] = static_cast<double>(map->leaf_count());
}
BENCHMARK(BM_OccupancyInsert)->Unit(benchmark::kMillisecond);

void BM_CoverageRound(benchmark::State& state) {
  const FirstFlight& f = ReferenceFirstFlight();
  const auto map = MapOfTheFirstFlight();
  const auto spec = spec::DefaultMissionSpec().planner();
  const auto& coverage = spec.coverage();
  const double crop_m = spec.polar_radius_m() - spec.crop_box().radial_margin_m();
  CoverageCandidateOptions candidates;
  candidates.polar_radius_m = spec.polar_radius_m();
  candidates.bearing_step_rad = geometry::DegToRad(coverage.bearing_step_deg());
  candidates.min_z_m = spec.initial_height_m();
  candidates.max_z_m = 5.15;
  candidates.height_step_m = coverage.height_step_m();
  candidates.pitches_rad.clear();
  for (const double pitch_deg : coverage.pitches_deg()) candidates.pitches_rad.push_back(geometry::DegToRad(pitch_deg));
  candidates.ring_radius_m = 1.0 + coverage.ring_offset_m();
  candidates.ring_z_m = 4.5 + coverage.above_top_m();
  candidates.ring_pitch_rad = geometry::DegToRad(coverage.ring_pitch_deg());
  occupancy::ViewGainOptions gain;
  gain.max_range_m = coverage.max_view_distance_m();
  gain.max_incidence_rad = geometry::DegToRad(coverage.max_incidence_deg());
  CoverageSelectionOptions selection;
  selection.max_views = coverage.max_views_per_tour();
  selection.min_gain_voxels = coverage.min_gain_voxels();
  selection.cost_offset_s = coverage.cost_offset_s();
  selection.limits = LimitsForRadius(spec, spec.polar_radius_m());
  selection.polar_radius_m = spec.polar_radius_m();
  selection.ring_radius_m = candidates.ring_radius_m;
  selection.ring_z_m = candidates.ring_z_m;
  CoverageView here;
  here.view.position_m = Eigen::Vector3d(4, 0, 5.15);
  candidates.min_gain_voxels = coverage.min_gain_voxels();
  candidates.min_close_share = coverage.min_close_view_share();
  size_t frontier_voxels = 0, picked = 0;
  std::vector<double> ring_shares, cylinder_shares;
  for (auto _ : state) {
    const occupancy::OccupancyGrid grid = map->Snapshot(Eigen::Vector3d(-crop_m, -crop_m, 0.0),
                                                        Eigen::Vector3d(crop_m, crop_m, candidates.ring_z_m + 1.0));
    const std::vector<occupancy::FrontierVoxel> frontier =
        occupancy::FindSurfaceFrontier(grid, {crop_m, 0.25, 4.5 + 2 * grid.resolution_m()});
    const std::vector<CoverageView> views = EvaluateCandidateViews(grid, frontier, candidates, f.camera, gain);
    const CoverageSelection chosen = SelectCoverageViews(views, static_cast<int>(frontier.size()), here, selection);
    frontier_voxels = frontier.size();
    picked = chosen.order.size();
    ring_shares.clear();
    cylinder_shares.clear();
    for (const CoverageView& view : views) {
      if (view.close_share >= 0) (view.on_ring ? ring_shares : cylinder_shares).push_back(view.close_share);
    }
    benchmark::DoNotOptimize(chosen);
  }
  state.counters["frontier_voxels"] = static_cast<double>(frontier_voxels);
  state.counters["views_picked"] = static_cast<double>(picked);
  // The close-structure share of the candidates it was computed for (those with enough gain).
  auto median = [](std::vector<double> v) {
    if (v.empty()) return -1.0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  state.counters["ring_close_share_median"] = median(ring_shares);
  state.counters["cylinder_close_share_median"] = median(cylinder_shares);
  state.counters["ring_checked"] = static_cast<double>(ring_shares.size());
}
BENCHMARK(BM_CoverageRound)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace uavrecon::planner
