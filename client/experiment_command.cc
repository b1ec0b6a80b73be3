#include "client/experiment_command.h"

#include <algorithm>
#include <atomic>
#include <fstream>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <span>
#include <sstream>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "client/exit_codes.h"
#include "client/experiment_report.h"
#include "client/spec_loading.h"
#include "sim/eval/icp_fitness.h"
#include "sim/mission/mission_runner.h"
#include "sim/mission/result_files.h"
#include "sim/spec/defaults.h"
#include "sim/spec/json.h"

namespace uavrecon::client {
namespace {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;

enum class ExperimentKind { kThesis, kCoverage };

struct ExperimentArgs {
  std::string out_dir;
  std::string spec_path;  // empty: the default spec
  int seeds = 5;
  // One mission per core: two single-thread missions side by side make more sim seconds per
  // wall second than one two-thread mission (docs/mission.md, Speed).
  int jobs = static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 64u));
  double max_sim_time_s = -1;
  bool report_only = false;
  ExperimentKind kind = ExperimentKind::kThesis;
  // kCoverage: the dense scores' period, so the time to a dense recall level is resolved.
  double dense_metrics_period_s = 5.0;
};

struct Strategy {
  const char* folder;
  const char* label;
  v1::PlannerStrategy strategy;
  v1::MapSource map_source = v1::SPARSE;
};
// `experiment thesis`: the thesis's comparison, every NBV strategy with the thesis's helix.
constexpr Strategy kThesisStrategies[] = {
    {"helix", "helix, 10 rotations (Table 5.1)", v1::HELIX},
    {"density-nbv", "thesis method (Table 5.3)", v1::DENSITY_NBV},
    {"nbv-plus", "NBV+", v1::DENSITY_NBV_PLUS},
};
// `experiment coverage` (issue 19): the strategies on the dense model, with the spec's first
// flight; the thesis's method also planning on the dense model, to show what the model alone
// changes.
constexpr Strategy kCoverageStrategies[] = {
    {"helix", "helix, 10 rotations (Table 5.1)", v1::HELIX},
    {"density-nbv", "thesis method", v1::DENSITY_NBV},
    {"density-nbv-dense", "thesis method on the dense model", v1::DENSITY_NBV, v1::DENSE},
    {"nbv-plus", "NBV+", v1::DENSITY_NBV_PLUS},
    {"coverage", "coverage NBV (issue 19)", v1::COVERAGE_NBV},
    // Issue 24: not autonomous, it is given the true mesh; the bar the others are divided by.
    {"known-model", "known-model baseline (knows the object)", v1::KNOWN_MODEL_COVERAGE},
};


struct Job {
  const Strategy* strategy;
  uint64_t seed;
  fs::path dir;
  ExperimentRun run;
  std::vector<Eigen::Vector3f> cloud;
  std::string error;
};

std::string RunsCsv(const std::vector<Job>& jobs) {
  std::string csv =
      "strategy,seed,state,termination,sim_time_s,map_points,icp_fitness_vs_helix,recall,precision,f_score,"
      "time_to_recall_90_s,time_to_recall_95_s,path_length_m,ate_rmse_m,nbv_count,wall_time_s,real_time_factor,"
      "dense_recall,dense_precision,time_to_dense_recall_90_s,time_to_dense_recall_95_s,time_to_dense_recall_99_s\n";
  for (const Job& job : jobs) {
    if (!job.error.empty()) continue;
    const v1::MissionSummary& s = job.run.summary;
    absl::StrAppendFormat(&csv, "%s,%d,%s,%s,%.1f,%d,%.4f,%.4f,%.4f,%.4f,%.1f,%.1f,%.1f,%.4f,%d,%.1f,%.2f,%.4f,%.4f,%.1f,%.1f,%.1f\n",
                          job.strategy->folder, job.seed, v1::Mission::State_Name(job.run.state),
                          v1::TerminationReason_Name(s.termination_reason()), s.sim_time_s(), s.map_points(),
                          job.run.icp_fitness_vs_helix, s.recall(), s.precision(), s.f_score(), s.time_to_recall_90_s(),
                          s.time_to_recall_95_s(), s.path_length_m(), s.ate_rmse_m(), s.nbv_count(), s.wall_time_s(),
                          s.real_time_factor(), s.dense_recall(), s.dense_precision(), s.time_to_dense_recall_90_s(),
                          s.time_to_dense_recall_95_s(), s.time_to_dense_recall_99_s());
  }
  return csv;
}

// Reads a finished job's folder back (for --report-only): summary, metrics series, cloud.
// False (with job.error set) when the folder is incomplete.
bool LoadJobFromFolder(Job& job) {
  auto summary = mission::ReadSummaryJson(job.dir / "summary.json");
  std::ifstream metrics_file(job.dir / "metrics.csv");
  std::stringstream metrics_text;
  metrics_text << metrics_file.rdbuf();
  auto cloud = mission::ReadPlyCloud(job.dir / "cloud.ply");
  if (!summary.ok() || !metrics_file || !cloud.ok()) {
    job.error = absl::StrCat(job.dir.string(), " is incomplete (not run yet?)");
    return false;
  }
  std::vector<v1::MetricsSample> metrics = mission::ParseMetricsCsv(metrics_text.str());
  job.run = {job.strategy->label, job.seed, mission::MissionStateFor(summary->termination_reason()), *summary,
             std::move(metrics), -1};
  for (const auto& p : *cloud) job.cloud.push_back(p.position_m);
  return true;
}

int RunExperiment(const ExperimentArgs& args) {
  v1::MissionSpec base = spec::DefaultMissionSpec();
  if (!args.spec_path.empty()) {
    SpecOverrides overrides;
    overrides.max_sim_time_s = args.max_sim_time_s;
    auto loaded = LoadSpecWithOverrides(args.spec_path, overrides);
    if (!loaded.ok()) {
      std::cerr << loaded.status().message() << "\n";
      return kExitBadInput;
    }
    base = *loaded;
  } else if (args.max_sim_time_s > 0) {
    base.mutable_limits()->set_max_sim_time_s(args.max_sim_time_s);
  }
  const bool thesis = args.kind == ExperimentKind::kThesis;
  if (!thesis) base.mutable_dense()->set_metrics_period_s(args.dense_metrics_period_s);
  const std::span<const Strategy> strategies =
      thesis ? std::span<const Strategy>(kThesisStrategies) : std::span<const Strategy>(kCoverageStrategies);
  std::vector<Job> jobs;
  for (int seed = 1; seed <= args.seeds; ++seed) {
    for (const Strategy& strategy : strategies) {
      Job job;
      job.strategy = &strategy;
      job.seed = static_cast<uint64_t>(seed);
      job.dir = fs::path(args.out_dir) / strategy.folder / absl::StrCat("seed-", seed);
      jobs.push_back(std::move(job));
    }
  }
  mission::RunOptions options;
  options.base_dir = args.spec_path.empty() ? fs::path() : SpecBaseDir(args.spec_path);
  std::atomic<size_t> next{0};
  std::mutex print_mutex;
  auto worker = [&] {
    for (size_t i = next++; i < jobs.size(); i = next++) {
      Job& job = jobs[i];
      v1::MissionSpec spec = base;
      spec.set_seed(job.seed);
      spec.mutable_planner()->set_strategy(job.strategy->strategy);
      spec.mutable_planner()->set_map_source(job.strategy->map_source);
      // The thesis's reproduction flies the thesis's initial helix (3.2), whatever the base
      // spec's first flight, so its figures stay comparable with docs/experiments.md.
      if (thesis) spec.mutable_planner()->set_first_flight(v1::THESIS_HELIX);
      auto result = mission::RunMission(spec, options, nullptr, nullptr);
      std::lock_guard lock(print_mutex);
      if (!result.ok()) {
        job.error = std::string(result.status().message());
        std::cerr << job.strategy->folder << " seed " << job.seed << ": " << job.error << "\n";
        continue;
      }
      absl::Status written = mission::WriteResultDirectory(job.dir, *result);
      if (written.ok()) written = WriteSpecJson(job.dir / "spec.json", spec);
      if (!written.ok()) {
        job.error = std::string(written.message());
      }
      job.run = {job.strategy->label, job.seed, result->state, result->summary, result->metrics, -1};
      for (const auto& p : result->cloud) job.cloud.push_back(p.position_m);
      const v1::MissionSummary& s = result->summary;
      std::cerr << absl::StrFormat("[%d/%d] %-12s seed %d: %s %s after %.0f s sim (%.0f s wall): %d points, recall %.3f\n",
                                   i + 1, jobs.size(), job.strategy->folder, job.seed,
                                   v1::Mission::State_Name(result->state),
                                   v1::TerminationReason_Name(s.termination_reason()), s.sim_time_s(), s.wall_time_s(),
                                   s.map_points(), s.recall());
    }
  };
  if (args.report_only) {
    for (Job& job : jobs) {
      if (!LoadJobFromFolder(job)) std::cerr << "skipping " << job.error << "\n";
    }
  } else {
    std::vector<std::thread> threads;
    for (int j = 0; j < std::max(1, args.jobs); ++j) threads.emplace_back(worker);
    for (auto& thread : threads) thread.join();
  }

  // ICP fitness of each cloud against the helix cloud of its seed (thesis Tables 5.4, 5.9).
  for (Job& job : jobs) {
    if (job.strategy->strategy == v1::HELIX || !job.error.empty()) continue;
    for (const Job& helix : jobs) {
      if (helix.strategy->strategy != v1::HELIX || helix.seed != job.seed || !helix.error.empty()) continue;
      auto icp = eval::CompareClouds(job.cloud, helix.cloud, base.eval().icp_max_correspondence_m());
      if (icp.ok()) job.run.icp_fitness_vs_helix = icp->fitness;
    }
  }
  std::vector<ExperimentRun> runs;
  int errors = 0;
  for (const Job& job : jobs) {
    if (!job.error.empty()) {
      ++errors;
      continue;
    }
    runs.push_back(job.run);
  }
  std::string table = ExperimentTableMarkdown(runs);
  if (const std::string ratios = KnownModelRatioMarkdown(runs); !ratios.empty()) absl::StrAppend(&table, "\n", ratios);
  const fs::path out(args.out_dir);
  for (const auto& [name, bytes] : {std::pair<const char*, std::string>{"table.md", table},
                                    {"runs.csv", RunsCsv(jobs)},
                                    {"points_recall.svg", ExperimentPlotSvg(runs)}}) {
    if (absl::Status s = mission::WriteFileAtomically(out / name, bytes); !s.ok()) {
      std::cerr << s.message() << "\n";
      return kExitError;
    }
  }
  std::cout << table;
  std::cerr << absl::StrFormat("%d of %d missions; table.md, runs.csv, points_recall.svg and the result folders in %s\n",
                               runs.size(), jobs.size(), args.out_dir);
  if (args.report_only) return runs.empty() ? kExitBadInput : kExitOk;
  return errors == 0 ? kExitOk : kExitError;
}

}  // namespace

void AddExperimentCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<ExperimentArgs>();
  CLI::App* experiment = app.add_subcommand("experiment", "Run a reference experiment");
  experiment->require_subcommand(1);
  CLI::App* thesis = experiment->add_subcommand(
      "thesis", "Helix baseline, the thesis's density-NBV method and NBV+ over N seeds (all with the thesis's initial helix), with tables and a plot");
  CLI::App* coverage = experiment->add_subcommand(
      "coverage", "Helix, the thesis's method (sparse and dense map), NBV+, COVERAGE_NBV and the known-model baseline "
                  "over N seeds with the spec's first flight, scored on the dense model (time to 90/95/99% dense "
                  "recall, and as multiples of the baseline's)");
  for (CLI::App* command : {thesis, coverage}) {
    command->add_option("--out", args->out_dir, "Output folder")->required();
    command->add_option("--spec", args->spec_path, "Base spec (default: the default spec, thesis Table 5.3)");
    command->add_option("--seeds", args->seeds, "Seeds 1..N")->check(CLI::Range(1, 100))->capture_default_str();
    command->add_option("--jobs", args->jobs, "Missions at once (one core each; default: the cores)")->check(CLI::Range(1, 64))
        ->capture_default_str();
    command->add_option("--max-sim-time-s", args->max_sim_time_s, "Override limits.max_sim_time_s");
    command->add_flag("--report-only", args->report_only,
                      "Fly nothing: rebuild the tables and plot from the result folders already in --out "
                      "(missing ones are skipped, e.g. after an interrupted run)");
  }
  coverage->add_option("--dense-metrics-period-s", args->dense_metrics_period_s,
                       "dense.metrics_period_s of every mission (the resolution of the times to a dense recall)")
      ->check(CLI::Range(0.1, 600.0))->capture_default_str();
  coverage->callback([exit_code, args] {
    args->kind = ExperimentKind::kCoverage;
    std::error_code error;
    std::filesystem::create_directories(args->out_dir, error);
    if (error) {
      std::cerr << "cannot create " << args->out_dir << ": " << error.message() << "\n";
      *exit_code = kExitBadInput;
      return;
    }
    *exit_code = RunExperiment(*args);
  });
  thesis->callback([exit_code, args] {
    std::error_code error;
    std::filesystem::create_directories(args->out_dir, error);
    if (error) {
      std::cerr << "cannot create " << args->out_dir << ": " << error.message() << "\n";
      *exit_code = kExitBadInput;
      return;
    }
    *exit_code = RunExperiment(*args);
  });
}

}  // namespace uavrecon::client
