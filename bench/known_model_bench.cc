// The known-model baseline's planning cost (issue 24, docs/planner.md "Known-model baseline"):
// the whole plan before take-off on the reference cylinder: 738 candidate views, which of the
// ground-truth samples (400 per m^2, inside the crop box) each sees by Embree occlusion queries
// on the true mesh, the greedy set cover to 99% and the two short tours.
// Run on one core: taskset -c 0 build/bench/known_model_bench
#include <cmath>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "sim/camera/renderer.h"
#include "sim/known_model/known_model_plan.h"
#include "sim/mission/cloud_evaluation.h"
#include "sim/spec/defaults.h"
#include "sim/world/scene.h"

namespace uavrecon::known_model {
namespace {

void BM_KnownModelPlan(benchmark::State& state) {
  uavrecon::v1::MissionSpec spec = spec::DefaultMissionSpec();
  spec.mutable_planner()->set_strategy(uavrecon::v1::KNOWN_MODEL_COVERAGE);
  auto scene = world::Scene::Create(spec.scene(), spec.seed()).value();
  auto renderer = camera::StereoRenderer::Create(spec.camera(), scene.get(), spec.seed()).value();
  planner::PlannerCamera camera;
  camera.model = renderer->intrinsics();
  camera.T_body_camera = renderer->T_body_camera();
  // The samples the mission scores and plans on.
  const world::SurfaceSamples inside =
      mission::CropSamplesForEvaluation(mission::MissionGroundTruth(spec, *scene), spec.planner());
  const std::vector<Eigen::Vector3f>& points_m = inside.points_m;
  const std::vector<Eigen::Vector3f>& normals = inside.normals;
  KnownModelPlan plan;
  for (auto _ : state) {
    plan = PlanKnownModelCoverage(spec, *scene, points_m, normals, camera, Eigen::Vector3d(4.0, 0.0, 0.0), M_PI).value();
    benchmark::DoNotOptimize(plan.tour.views.data());
  }
  state.counters["candidates"] = plan.candidates;
  state.counters["samples"] = plan.samples;
  state.counters["views"] = static_cast<double>(plan.tour.views.size());
  state.counters["first_tour_views"] = plan.first_tour_views;
  state.counters["planned_coverage"] = plan.tour.planned_coverage;
}
BENCHMARK(BM_KnownModelPlan)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace uavrecon::known_model
