#include "client/run_command.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/exit_codes.h"
#include "client/progress_printer.h"
#include "client/spec_loading.h"
#include "sim/mission/mission_runner.h"
#include "sim/mission/result_files.h"
#include "sim/mission/result_folder.h"
#include "sim/spec/json.h"

namespace uavrecon::client {
namespace v1 = uavrecon::v1;
namespace {

struct RunArgs {
  std::string spec_path;
  std::string out_dir;
  std::string planner;
  int64_t seed = -1;
  bool json = false;
  int threads = DefaultMissionThreads();
  ExternalPlannerArgs external;
};

int Run(const RunArgs& args) {
  auto spec = LoadSpecWithOverrides(args.spec_path, {.planner = args.planner, .seed = args.seed});
  if (!spec.ok()) {
    std::cerr << spec.status().message() << "\n";
    return kExitBadInput;
  }
  PrintSpecWarnings(*spec, args.spec_path, std::cerr);
  return RunMissionIntoFolder(*spec, SpecBaseDir(args.spec_path), args.out_dir, args.json, {},
                              args.threads, args.external);
}

}  // namespace

int DefaultMissionThreads() { return std::thread::hardware_concurrency() >= 2 ? 2 : 1; }

int RunMissionIntoFolder(const v1::MissionSpec& spec, const std::filesystem::path& base_dir,
                         const std::filesystem::path& out_dir, bool json,
                         const std::map<std::string, std::string>& labels, int threads,
                         const ExternalPlannerArgs& external) {
  ProgressPrinter progress;
  mission::RunOptions options;
  options.base_dir = base_dir;
  options.threads = threads;
  std::unique_ptr<ExternalPlannerHost> host;
  if (spec.planner().strategy() == v1::EXTERNAL) {
    absl::StatusOr<std::unique_ptr<ExternalPlannerHost>> started = ExternalPlannerHost::Start(spec.planner().external(), external);
    if (!started.ok()) {
      std::cerr << started.status().message() << "\n";
      return kExitBadInput;
    }
    host = *std::move(started);
    options.external_planner = host->link();
    options.mission_name = "missions/local";
  }
  auto result = mission::RunMission(spec, options, &progress, nullptr);
  if (host != nullptr) {
    host->Finish(mission::PlannerClosingOf(result));
  }
  progress.Finish();
  if (!result.ok()) {
    std::cerr << result.status().message() << "\n";
    return kExitBadInput;
  }
  absl::Status written = mission::WriteResultDirectory(out_dir, *result);
  if (written.ok()) written = WriteSpecJson(out_dir / "spec.json", spec);
  if (written.ok() && !labels.empty()) {
    written = mission::WriteFileAtomically(out_dir / "labels.json", mission::LabelsJsonBytes(labels));
  }
  if (!written.ok()) {
    std::cerr << written.message() << "\n";
    return kExitBadInput;
  }
  const v1::MissionSummary& s = result->summary;
  if (json) {
    absl::StatusOr<std::string> summary_json = mission::SummaryJsonBytes(s);
    if (!summary_json.ok()) {
      std::cerr << summary_json.status().message() << "\n";
      return kExitError;
    }
    std::cout << *summary_json;
  } else {
    std::cerr << absl::StrFormat(
        "%s: %s after %.1f s sim (%.1f s wall, RTF %.2f): %d points, recall %.1f%%, precision %.1f%%, F %.3f, "
        "ATE %.3f m, path %.1f m, %d NBVs\nresults in %s\n",
        v1::Mission::State_Name(result->state), s.message(), s.sim_time_s(), s.wall_time_s(), s.real_time_factor(),
        s.map_points(), 100 * s.recall(), 100 * s.precision(), s.f_score(), s.ate_rmse_m(), s.path_length_m(),
        s.nbv_count(), out_dir.string());
    if (!s.external_planner_name().empty()) {
      std::cerr << "external planner: " << s.external_planner_name()
                << (s.planner_done_reason().empty() ? "" : absl::StrCat(" (done: ", s.planner_done_reason(), ")"))
                << "\n";
    }
    if (s.dense_keyframes() > 0) {
      std::cerr << absl::StrFormat(
          "dense model: %d keyframes, %d points, %d triangles, recall %.1f%%, precision %.1f%%, F %.3f\n",
          s.dense_keyframes(), s.dense_points(), s.mesh_triangles(), 100 * s.dense_recall(),
          100 * s.dense_precision(), s.dense_f_score());
    }
    const v1::StageTimes& t = s.stage_ms_per_frame();
    std::cerr << absl::StrFormat(
        "ms per frame (%d frames): render %.1f, ORB %.1f, stereo %.1f, tracking %.1f, mapping+BA %.1f "
        "(BA %.1f), dense %.1f, planner %.1f, eval %.1f, physics %.1f; loop %.1f; peak memory %.0f MiB\n",
        t.camera_frames(), t.render_ms(), t.orb_ms(), t.stereo_ms(), t.tracking_ms(), t.local_mapping_ms(),
        t.bundle_adjustment_ms(), t.dense_ms(), t.planner_ms(), t.eval_ms(), t.physics_ms(), t.total_ms(),
        static_cast<double>(s.peak_resident_bytes()) / (1 << 20));
  }
  return result->state == v1::Mission::SUCCEEDED ? kExitOk : kExitMissionFailed;
}

void AddRunCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand("run", "Run one mission embedded and write its result files");
  run->add_option("--spec", args->spec_path, "Mission spec JSON (- for stdin)")->required();
  run->add_option("--out", args->out_dir, "Result folder")->required();
  run->add_option("--planner", args->planner, "Override the strategy: helix, double-helix, nbv, nbv-plus, coverage, known-model (the baseline given the true mesh), external (your planner: docs/planner-api.md)");
  run->add_option("--planner-command", args->external.command,
                  "EXTERNAL: the planner to start for the run (/bin/sh -c CMD; it finds the run in UAVRECON_PLANNER_*)");
  run->add_option("--planner-listen", args->external.listen,
                  "EXTERNAL: wait for a planner you start yourself on this loopback address (127.0.0.1:PORT)");
  run->add_option("--seed", args->seed, "Override the seed");
  run->add_flag("--json", args->json, "Print the summary as JSON on stdout");
  run->add_option("--threads", args->threads,
                  "1, or 2 to render the next frame while SLAM tracks this one (same results)")
      ->check(CLI::Range(1, 2))
      ->capture_default_str();
  run->callback([exit_code, args] { *exit_code = Run(*args); });
}

}  // namespace uavrecon::client
