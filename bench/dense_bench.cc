// The dense model's cost (issue 17, docs/dense.md) on 48 rendered 640x480 views of the
// reference cylinder: a ring of 24 views 4 m from the axis at 1.5 m and one at 3.5 m, facing
// it, with the true poses. Run on one core: taskset -c 0 build/bench/dense_bench
// BM_StereoDepth: one pair's depth (block matching and our filters). BM_BlockMatch: the block
// matching alone, OpenCV's StereoBM (0) against ours (1). BM_FuseKeyFrames: per iteration
// a new model and all 48 keyframes (depth + crop + fusion), counter ms_per_keyframe.
// BM_ExtractCloud / BM_ExtractMesh: the 48-view model as points with normals / marching cubes,
// what the end of a mission pays. BM_ExtractPoints: the same points without normals, what
// each refresh of the planner's dense map and each periodic dense score pays.
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "sim/camera/renderer.h"
#include "base/cpu_features.h"
#include "sim/dense/block_matcher.h"
#include "sim/dense/dense_mapper.h"
#include "sim/dense/stereo_depth.h"
#include "sim/geometry/pose.h"
#include "sim/spec/defaults.h"
#include "sim/world/scene.h"

namespace uavrecon::dense {
namespace {

struct Views {
  geometry::StereoCameraModel camera;
  std::vector<cv::Mat> left, right;
  std::vector<Eigen::Isometry3d> T_world_camera;
};

const Views& CylinderViews() {
  static const Views* views = [] {
    auto* v = new Views;
    const auto spec = spec::DefaultMissionSpec();
    auto scene = world::Scene::Create(spec.scene(), spec.seed());
    auto renderer = camera::StereoRenderer::Create(spec.camera(), scene->get(), spec.seed());
    v->camera = (*renderer)->intrinsics();
    camera::StereoFrame frame;
    int index = 0;
    for (const double height_m : {1.5, 3.5}) {
      for (int i = 0; i < 24; ++i, ++index) {
        const double angle = 2 * M_PI * i / 24;
        const Eigen::Vector3d p(4 * std::cos(angle), 4 * std::sin(angle), height_m);
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.translation() = p;
        T.linear() = geometry::BodyRotationFromYawPitch(geometry::YawFacingAxis(p), 0.0);
        (*renderer)->RenderStereo(T, index / 10.0, index, false, &frame);
        v->left.push_back(frame.left.clone());
        v->right.push_back(frame.right.clone());
        v->T_world_camera.push_back(T * (*renderer)->T_body_camera());
      }
    }
    return v;
  }();
  return *views;
}

// The mission's fusion region for the default spec (the planner's crop box).
FusionRegion DefaultRegion() {
  const auto planner = spec::DefaultMissionSpec().planner();
  FusionRegion region;
  region.radius_m = planner.polar_radius_m() - planner.crop_box().radial_margin_m();
  region.min_z_m = planner.crop_box().min_z_m();
  region.max_z_m = planner.crop_box().max_z_m();
  return region;
}

std::unique_ptr<DenseMapper> FusedModel() {
  const Views& v = CylinderViews();
  auto mapper = DenseMapper::Create(spec::DefaultMissionSpec().dense(), v.camera, DefaultRegion());
  for (size_t i = 0; i < v.left.size(); ++i) {
    (void)(*mapper)->AddKeyFrame(i / 10.0, v.left[i], v.right[i], v.T_world_camera[i]);
  }
  return std::move(*mapper);
}

void BM_StereoDepth(benchmark::State& state) {
  const Views& v = CylinderViews();
  const StereoDepthOptions options = StereoDepthOptionsFromSpec(spec::DefaultMissionSpec().dense());
  for (auto _ : state) benchmark::DoNotOptimize(DepthFromStereo(v.left[0], v.right[0], v.camera, options));
}
BENCHMARK(BM_StereoDepth)->Unit(benchmark::kMillisecond);

// The block matcher alone on one pair: arg 0 OpenCV's StereoBM, arg 1 ours (AVX2; skipped on a
// CPU without it), the same bytes.
void BM_BlockMatch(benchmark::State& state) {
  const Views& v = CylinderViews();
  const StereoDepthOptions depth = StereoDepthOptionsFromSpec(spec::DefaultMissionSpec().dense());
  const BlockMatchOptions options{depth.num_disparities, depth.block_size_px, depth.uniqueness_ratio_percent,
                                  depth.texture_threshold};
  const auto kernel = state.range(0) == 0 ? internal::BlockMatchKernel::kOpenCv : internal::BlockMatchKernel::kAvx2;
  if (kernel == internal::BlockMatchKernel::kAvx2 && !base::CpuHasAvx2()) {
    state.SkipWithError("no AVX2 on this CPU");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(internal::MatchBlocksWith(v.left[0], v.right[0], options, kernel));
}
BENCHMARK(BM_BlockMatch)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_FuseKeyFrames(benchmark::State& state) {
  const Views& v = CylinderViews();
  double seconds = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(FusedModel());
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  state.counters["ms_per_keyframe"] =
      1e3 * seconds / (static_cast<double>(state.iterations()) * static_cast<double>(v.left.size()));
}
BENCHMARK(BM_FuseKeyFrames)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ExtractCloud(benchmark::State& state) {
  const std::unique_ptr<DenseMapper> model = FusedModel();
  size_t points = 0;
  for (auto _ : state) points = model->ExtractCloud().points_m.size();
  state.counters["points"] = static_cast<double>(points);
}
BENCHMARK(BM_ExtractCloud)->Unit(benchmark::kMillisecond);

void BM_ExtractPoints(benchmark::State& state) {
  const std::unique_ptr<DenseMapper> model = FusedModel();
  size_t points = 0;
  for (auto _ : state) points = model->ExtractPoints().size();
  state.counters["points"] = static_cast<double>(points);
}
BENCHMARK(BM_ExtractPoints)->Unit(benchmark::kMillisecond);

void BM_ExtractMesh(benchmark::State& state) {
  const std::unique_ptr<DenseMapper> model = FusedModel();
  size_t triangles = 0;
  for (auto _ : state) triangles = model->ExtractMesh().triangles.size();
  state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK(BM_ExtractMesh)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace uavrecon::dense

// main: bench/bench_main.cc (portable libm first, then the benchmarks).
