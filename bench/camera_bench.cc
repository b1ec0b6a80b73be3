// Rendering speed of one 640x480 stereo pair of the reference scene (cylinder, ground), one
// core: from 4 m (the helix) and from 2.2 m (inspection, the wall fills most of the image);
// the analytic cylinder (the renderer's default) and, for comparison, its 720-segment mesh
// through Embree. Reports the time per pair and primary rays per second.
#include <benchmark/benchmark.h>

#include "sim/camera/renderer.h"
#include "sim/geometry/pose.h"
#include "sim/spec/defaults.h"
#include "sim/world/scene.h"

namespace {

using namespace uavrecon;

void RenderReferenceStereoPair(benchmark::State& state, int edge_samples, double distance_m = 4.0,
                               bool as_mesh = false) {
  auto spec = spec::DefaultMissionSpec();
  spec.mutable_camera()->set_edge_samples_per_pixel(edge_samples);
  auto scene = world::Scene::Create(spec.scene(), spec.seed());
  auto renderer = camera::StereoRenderer::Create(spec.camera(), scene->get(), spec.seed(), as_mesh);
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  T_world_body.translation() = Eigen::Vector3d(distance_m, 0.0, 2.0);
  T_world_body.linear() =
      geometry::BodyRotationFromYawPitch(geometry::YawFacingAxis(T_world_body.translation()), 0.17);
  camera::StereoFrame frame;
  int64_t index = 0;
  for (auto _ : state) {
    (*renderer)->RenderStereo(T_world_body, 0.1 * index, index, false, &frame);
    benchmark::DoNotOptimize(frame.left.data);
    ++index;
  }
  const int64_t rays_per_pair = 2LL * spec.camera().width_px() * spec.camera().height_px();
  state.SetItemsProcessed(state.iterations() * rays_per_pair);
  state.counters["pairs_per_s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}

void BM_RenderStereoPair_Reference(benchmark::State& state) { RenderReferenceStereoPair(state, 4); }
void BM_RenderStereoPair_NoEdgeAA(benchmark::State& state) { RenderReferenceStereoPair(state, 1); }
void BM_RenderStereoPair_ReferenceMesh(benchmark::State& state) { RenderReferenceStereoPair(state, 4, 4.0, true); }
void BM_RenderStereoPair_CloseUp(benchmark::State& state) { RenderReferenceStereoPair(state, 4, 2.2); }
void BM_RenderStereoPair_CloseUpMesh(benchmark::State& state) { RenderReferenceStereoPair(state, 4, 2.2, true); }

BENCHMARK(BM_RenderStereoPair_Reference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderStereoPair_NoEdgeAA)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderStereoPair_ReferenceMesh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderStereoPair_CloseUp)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderStereoPair_CloseUpMesh)->Unit(benchmark::kMillisecond);

}  // namespace

// main: bench/bench_main.cc (portable libm first, then the benchmarks).
