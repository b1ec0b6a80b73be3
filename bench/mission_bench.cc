// Real-time factor of the reference mission (issue 7): the default spec (thesis Table 5.3,
// 640x480 stereo at 10 Hz, 1000 features, DENSITY_NBV), the first 40 sim seconds (take-off
// and the start of the initial helix: rendering, SLAM with keyframes and BA, planner updates
// and metrics every second). Argument: mission threads (RunOptions::threads): 1 on one core
// (`taskset -c 0`), 2 for the render/SLAM pipeline on two cores.
// Counters: rtf (sim s per wall s; target >= 5), the share of wall time of each stage (with
// two threads the stages overlap, so the shares add up to more than 1), and the process's peak
// resident memory (target <= 512 MiB).
#include <benchmark/benchmark.h>

#include "sim/mission/mission_runner.h"
#include "sim/spec/defaults.h"

namespace uavrecon::mission {
namespace {

void BM_ReferenceMission40s(benchmark::State& state) {
  uavrecon::v1::MissionSpec spec = spec::DefaultMissionSpec();
  spec.mutable_limits()->set_max_sim_time_s(40.0);
  RunOptions options;
  options.threads = static_cast<int>(state.range(0));
  StageTimes times;
  double sim_s = 0, peak_bytes = 0;
  for (auto _ : state) {
    auto result = RunMission(spec, options, nullptr, nullptr);
    if (!result.ok()) {
      state.SkipWithError(std::string(result.status().message()).c_str());
      return;
    }
    const StageTimes& t = result->stage_times;
    times.render_s += t.render_s;
    times.orb_s += t.orb_s;
    times.stereo_s += t.stereo_s;
    times.tracking_s += t.tracking_s;
    times.local_mapping_s += t.local_mapping_s;
    times.bundle_adjustment_s += t.bundle_adjustment_s;
    times.planner_s += t.planner_s;
    times.eval_s += t.eval_s;
    times.physics_s += t.physics_s;
    times.total_s += t.total_s;
    sim_s += result->summary.sim_time_s();
    peak_bytes = static_cast<double>(result->summary.peak_resident_bytes());
  }
  auto share = [&](double s) { return times.total_s > 0 ? s / times.total_s : 0.0; };
  state.counters["rtf"] = sim_s / times.total_s;
  state.counters["render"] = share(times.render_s);
  state.counters["orb"] = share(times.orb_s);
  state.counters["stereo"] = share(times.stereo_s);
  state.counters["tracking"] = share(times.tracking_s);
  state.counters["mapping_ba"] = share(times.local_mapping_s);
  state.counters["planner"] = share(times.planner_s);
  state.counters["eval"] = share(times.eval_s);
  state.counters["physics"] = share(times.physics_s);
  state.counters["peak_rss_MiB"] = peak_bytes / (1 << 20);
}
BENCHMARK(BM_ReferenceMission40s)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace uavrecon::mission

// main: bench/bench_main.cc (portable libm first, then the benchmarks).
