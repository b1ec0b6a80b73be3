// One NBV planning update of the coverage planner (issue 6): crop box, octree, low-density
// centroids, normals, NBVs on the cylinder (thesis 3.3-3.4) and NBV+ ordering (greedy + 2-opt)
// on a 20,000-point synthetic map. Target: at most 5 ms on one core.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "sim/geometry/angles.h"
#include "sim/planner/nbv_ordering.h"
#include "sim/planner/nbv_pipeline.h"
#include "sim/planner/polar_trajectory.h"

namespace uavrecon::planner {
namespace {

// The thesis object (Table 5.3): a cylinder of radius 1 m and 4.5 m height, observed as
// 20,000 map points with 1 cm noise, with three poorly observed patches (holes keeping 3% of
// the points, as weak texture leaves them) and a sparsely observed top.
std::vector<MapPoint> CylinderMapWithHoles() {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> height(0.05, 4.5);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<MapPoint> map;
  for (int i = 0; i < 100; ++i) {
    const double r = 0.95 * std::sqrt(unit(rng));
    const double a = angle(rng);
    map.push_back({Eigen::Vector3f(static_cast<float>(r * std::cos(a)),
                                   static_cast<float>(r * std::sin(a)), 4.5f),
                   2});
  }
  while (map.size() < 20000) {
    const double a = angle(rng);
    const double z = height(rng);
    const bool in_hole = (std::abs(a - 0.5) < 0.35 && std::abs(z - 1.5) < 0.5) ||
                         (std::abs(a + 2.0) < 0.25 && std::abs(z - 3.5) < 0.4) ||
                         (std::abs(a - 2.6) < 0.3 && std::abs(z - 0.6) < 0.3);
    if (in_hole && unit(rng) > 0.03) continue;
    const double r = 1.0 + noise(rng);
    map.push_back({Eigen::Vector3f(static_cast<float>(r * std::cos(a)),
                                   static_cast<float>(r * std::sin(a)), static_cast<float>(z)),
                   3});
  }
  return map;
}

// The default spec's values (sim/spec/defaults.cc).
NbvPipelineOptions DefaultOptions() {
  NbvPipelineOptions options;
  options.crop = {3.5, 0.05, 20.0};
  options.voxel_resolution_m = 0.4;
  options.nop_threshold = 5;
  options.normal_neighbours = 20;
  options.placement = {4.0, 0.5, geometry::DegToRad(10.0), 0.5, 5.5};
  options.max_visits_per_voxel = 2;
  options.cover_top = true;
  options.top_pitch_rad = geometry::DegToRad(35.0);
  return options;
}

// state.range(0): the NoP threshold (5 is the default; 20 makes many more NBVs to order).
void BM_PlannerUpdate20k(benchmark::State& state) {
  const std::vector<MapPoint> map = CylinderMapWithHoles();
  NbvPipelineOptions options = DefaultOptions();
  options.nop_threshold = static_cast<int>(state.range(0));
  const std::map<VoxelKey, int> visits;
  size_t nbvs = 0;
  for (auto _ : state) {
    NbvPipelineResult result = PlanNextBestViews(map, options, visits);
    std::vector<CylinderPoint> points;
    points.reserve(result.nbvs.size());
    for (const NbvCandidate& nbv : result.nbvs) {
      points.push_back(
          {std::atan2(nbv.view.position_m.y(), nbv.view.position_m.x()), nbv.view.position_m.z()});
    }
    std::vector<int> order = OrderTour({0.0, 5.0}, points, 4.0);
    benchmark::DoNotOptimize(order.data());
    nbvs = result.nbvs.size();
  }
  state.counters["nbvs"] = static_cast<double>(nbvs);
  state.counters["map_points"] = static_cast<double>(map.size());
}
BENCHMARK(BM_PlannerUpdate20k)->Arg(5)->Arg(20)->Unit(benchmark::kMillisecond);

// The parts on their own, to see where the time goes.
void BM_CropAndOctree20k(benchmark::State& state) {
  const std::vector<MapPoint> map = CylinderMapWithHoles();
  const NbvPipelineOptions options = DefaultOptions();
  for (auto _ : state) {
    const DensityOctree octree(CropToPolarBox(map, options.crop), options.voxel_resolution_m);
    std::vector<DensityVoxel> low = octree.LowDensityVoxels(options.nop_threshold);
    benchmark::DoNotOptimize(low.data());
  }
}
BENCHMARK(BM_CropAndOctree20k)->Unit(benchmark::kMillisecond);

// SetpointAt's work at the physics rate: a 100-waypoint tour on the cylinder, sampled at 500 Hz.
void BM_CylinderTourSetpoint(benchmark::State& state) {
  MotionLimits limits;
  limits.blend_time_s = 2.4;
  std::vector<CylinderWaypoint> waypoints;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> step(-1.0, 1.0);
  double theta = 0.0;
  for (int i = 0; i <= 100; ++i) {
    waypoints.push_back({theta, 2.5 + 2.0 * step(rng), 0.17, 0.0});
    theta += step(rng);
  }
  const CylinderPath path = CylinderPath::Through(4.0, waypoints, limits);
  double t = 0.0;
  for (auto _ : state) {
    geometry::PoseSetpoint setpoint = path.Evaluate(t);
    benchmark::DoNotOptimize(setpoint);
    t += 0.002;
    if (t > path.duration_s()) t = 0.0;
  }
}
BENCHMARK(BM_CylinderTourSetpoint);

}  // namespace
}  // namespace uavrecon::planner

// main: bench/bench_main.cc (portable libm first, then the benchmarks).
