// Real-time factor of the reference mission (issues 7 and 20): the default spec (thesis
// Table 5.3, 640x480 stereo at 10 Hz, 1000 features, DENSITY_NBV) for its first 150 sim
// seconds: take-off, the initial helix (to ~40 s), the first NBV plan and ~110 s of
// inspection, where the map grows fastest. Arguments: mission threads (RunOptions::threads;
// 1 on one core with `taskset -c 0`, 2 for the render/SLAM pipeline on two cores) and the sim
// seconds flown, and whether the dense model (spec.dense, issue 17) is on: the pair {1, 150,
// 1} / {1, 150, 0} measures its whole cost, cache effects included, beside its own dense_ms.
// Counters: rtf (sim s per wall s; targets >= 5 on one core, >= 10 on two), each stage's
// wall-clock milliseconds per camera frame (MissionSummary.stage_ms_per_frame; with two
// threads the stages overlap, so they add up to more than loop_ms), and the process's peak
// resident memory (target <= 512 MiB).
#include <benchmark/benchmark.h>

#include "sim/mission/mission_runner.h"
#include "sim/spec/defaults.h"

namespace uavrecon::mission {
namespace {

void BM_ReferenceMission(benchmark::State& state) {
  uavrecon::v1::MissionSpec spec = spec::DefaultMissionSpec();
  spec.mutable_limits()->set_max_sim_time_s(static_cast<double>(state.range(1)));
  spec.mutable_dense()->set_enabled(state.range(2) != 0);
  RunOptions options;
  options.threads = static_cast<int>(state.range(0));
  uavrecon::v1::MissionSummary summary;
  for (auto _ : state) {
    auto result = RunMission(spec, options, nullptr, nullptr);
    if (!result.ok()) {
      state.SkipWithError(std::string(result.status().message()).c_str());
      return;
    }
    summary = result->summary;
  }
  const uavrecon::v1::StageTimes& ms = summary.stage_ms_per_frame();
  state.counters["rtf"] = summary.real_time_factor();
  state.counters["render_ms"] = ms.render_ms();
  state.counters["orb_ms"] = ms.orb_ms();
  state.counters["stereo_ms"] = ms.stereo_ms();
  state.counters["tracking_ms"] = ms.tracking_ms();
  state.counters["mapping_ms"] = ms.local_mapping_ms();  // BA included
  state.counters["ba_ms"] = ms.bundle_adjustment_ms();
  state.counters["planner_ms"] = ms.planner_ms();
  state.counters["eval_ms"] = ms.eval_ms();
  state.counters["physics_ms"] = ms.physics_ms();
  state.counters["dense_ms"] = ms.dense_ms();  // depth, fusion, periodic and final extraction + scores
  state.counters["loop_ms"] = ms.total_ms();
  state.counters["dense_share"] = ms.total_ms() > 0 ? ms.dense_ms() / ms.total_ms() : 0;  // target <= 0.20
  state.counters["dense_recall"] = summary.dense_recall();
  state.counters["keyframes"] = summary.keyframes();
  state.counters["recall"] = summary.recall();
  state.counters["peak_rss_MiB"] = static_cast<double>(summary.peak_resident_bytes()) / (1 << 20);
}
BENCHMARK(BM_ReferenceMission)
    ->ArgNames({"threads", "sim_s", "dense"})
    ->Args({1, 150, 1})
    ->Args({1, 150, 0})
    ->Args({2, 150, 1})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
}  // namespace uavrecon::mission

// main: bench/bench_main.cc (portable libm first, then the benchmarks).
