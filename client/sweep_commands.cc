#include "client/sweep_commands.h"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/exit_codes.h"
#include "client/remote_connection.h"
#include "client/run_command.h"
#include "client/sweep_report.h"
#include "client/sweep_spec.h"
#include "nlohmann/json.hpp"
#include "sim/mission/result_files.h"

namespace uavrecon::client {
namespace {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;

struct SweepArgs {
  std::string sweep_path;
  std::string sweep_id;
  int trials = 0;
  int index = -1;
  int threads = 1;
  std::string out_dir;
  bool json = false;
  RemoteOptions remote;
};

// The sweep, or nothing after printing why (every command then exits kExitBadInput).
std::optional<Sweep> Load(const SweepArgs& args, bool files_are_remote) {
  SweepLoadOptions options;
  options.sweep_id = args.sweep_id;
  options.files_are_remote = files_are_remote;
  options.trials = args.trials;
  absl::StatusOr<Sweep> sweep = LoadSweep(args.sweep_path, options);
  if (!sweep.ok()) {
    std::cerr << "uavrecon: " << sweep.status().message() << "\n";
    return std::nullopt;
  }
  return *std::move(sweep);
}

int Count(const SweepArgs& args) {
  std::optional<Sweep> sweep = Load(args, false);
  if (!sweep.has_value()) return kExitBadInput;
  std::cout << sweep->missions.size() << "\n";
  return kExitOk;
}

int Expand(const SweepArgs& args) {
  std::optional<Sweep> sweep = Load(args, false);
  if (!sweep.has_value()) return kExitBadInput;
  if (args.json) {
    nlohmann::ordered_json missions = nlohmann::ordered_json::array();
    for (const SweepMission& m : sweep->missions) {
      missions.push_back({{"index", m.index}, {"mission_id", m.mission_id}, {"point", m.point}, {"trial", m.trial},
                          {"seed", m.spec.seed()}, {"settings", m.settings}, {"labels", m.labels}});
    }
    std::cout << nlohmann::ordered_json{{"sweep", sweep->id}, {"missions", missions}}.dump(1) << "\n";
    return kExitOk;
  }
  std::cout << absl::StrFormat("sweep %s: %d points x %d trials = %d missions\n", sweep->id, sweep->points.size(),
                               sweep->trials, sweep->missions.size());
  std::cout << absl::StrFormat("%-5s  %-30s  %-5s  %-5s  %s\n", "index", "mission", "trial", "seed", "point (settings)");
  for (const SweepMission& m : sweep->missions) {
    std::cout << absl::StrFormat("%-5d  %-30s  %-5d  %-5d  %s (%s)\n", m.index, m.mission_id, m.trial, m.spec.seed(),
                                 m.point, absl::StrJoin(m.settings, ", "));
  }
  return kExitOk;
}

int Submit(const SweepArgs& args) {
  std::optional<Sweep> sweep = Load(args, true);
  if (!sweep.has_value()) return kExitBadInput;
  auto stub = Connect(args.remote);
  int created = 0, existing = 0;
  for (const SweepMission& m : sweep->missions) {
    v1::CreateMissionRequest request;
    *request.mutable_mission()->mutable_spec() = m.spec;
    for (const auto& [key, value] : m.labels) (*request.mutable_mission()->mutable_labels())[key] = value;
    request.set_mission_id(m.mission_id);
    // No request_id: the fixed mission id already makes a retry safe (ALREADY_EXISTS = there).
    bool said_waiting = false;
    while (true) {
      v1::Mission mission;
      const grpc::Status status = stub->CreateMission(UnaryContext(args.remote).get(), request, &mission);
      if (status.ok()) {
        ++created;
        break;
      }
      if (status.error_code() == grpc::StatusCode::ALREADY_EXISTS) {
        ++existing;
        break;
      }
      if (status.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
        // The run queue is full: wait for missions to finish rather than fail half a sweep.
        if (!said_waiting) std::cerr << "uavrecon: the server's run queue is full; waiting to submit " << m.mission_id << "\n";
        said_waiting = true;
        std::this_thread::sleep_for(std::chrono::seconds(5));
        continue;
      }
      std::cerr << "uavrecon: sweep submit: " << created << " created before " << m.mission_id << " failed\n";
      return ReportRpcError(args.remote, absl::StrCat("submit ", m.mission_id), status);
    }
  }
  std::cerr << absl::StrFormat("sweep %s: %d missions created, %d already there; follow with "
                               "`uavrecon list --label sweep=%s`, then `uavrecon sweep report %s`\n",
                               sweep->id, created, existing, sweep->id, sweep->id);
  std::cout << sweep->id << "\n";
  return kExitOk;
}

int RunIndex(const SweepArgs& args) {
  std::optional<Sweep> sweep = Load(args, false);
  if (!sweep.has_value()) return kExitBadInput;
  if (args.index < 0 || args.index >= static_cast<int>(sweep->missions.size())) {
    std::cerr << "uavrecon: --index " << args.index << " is outside the sweep's 0.." << sweep->missions.size() - 1 << "\n";
    return kExitBadInput;
  }
  const SweepMission& m = sweep->missions[static_cast<size_t>(args.index)];
  std::cerr << absl::StrFormat("sweep %s mission %d/%d: %s, point %s, trial %d\n", sweep->id, m.index,
                               sweep->missions.size(), m.mission_id, m.point, m.trial);
  return RunMissionIntoFolder(m.spec, sweep->spec_base_dir, fs::path(args.out_dir) / m.mission_id, args.json, m.labels,
                              args.threads);
}

// Every mission labelled sweep=`sweep_id`, all pages.
absl::StatusOr<std::vector<v1::Mission>> ListSweep(v1::ReconService::Stub& stub, const RemoteOptions& options,
                                                   const std::string& sweep_id, int* exit_code) {
  std::vector<v1::Mission> missions;
  std::string token;
  do {
    v1::ListMissionsRequest request;
    request.set_filter(absl::StrCat("labels.sweep=", sweep_id));
    request.set_page_size(100);
    request.set_page_token(token);
    v1::ListMissionsResponse response;
    const grpc::Status status = stub.ListMissions(UnaryContext(options).get(), request, &response);
    if (!status.ok()) {
      *exit_code = ReportRpcError(options, "sweep report", status);
      return absl::UnavailableError("list failed");
    }
    for (v1::Mission& m : *response.mutable_missions()) missions.push_back(std::move(m));
    token = response.next_page_token();
  } while (!token.empty());
  return missions;
}

int Report(const SweepArgs& args) {
  if (absl::Status s = ValidateSweepId(args.sweep_id); !s.ok()) {
    std::cerr << "uavrecon: " << s.message() << "\n";
    return kExitBadInput;
  }
  auto stub = Connect(args.remote);
  int exit_code = kExitOk;
  absl::StatusOr<std::vector<v1::Mission>> missions = ListSweep(*stub, args.remote, args.sweep_id, &exit_code);
  if (!missions.ok()) return exit_code;
  if (missions->empty()) {
    std::cerr << "uavrecon: no missions are labelled sweep=" << args.sweep_id << "\n";
    return kExitNotFound;
  }
  std::vector<SweepRun> runs;
  std::map<std::pair<std::string, int>, std::string> by_point_trial;  // -> mission name
  int64_t first_start_s = 0, last_end_s = 0;
  double mission_wall_s = 0;  // the missions' own wall time, also known for imported ones
  int unfinished = 0;
  for (const v1::Mission& m : *missions) {
    SweepRun run;
    const auto label = [&](const char* key) {
      auto it = m.labels().find(key);
      return it == m.labels().end() ? std::string() : it->second;
    };
    run.point = label("sweep_point");
    if (!absl::SimpleAtoi(label("sweep_index"), &run.index) || !absl::SimpleAtoi(label("sweep_trial"), &run.trial)) {
      std::cerr << "uavrecon: " << m.name() << " has no sweep_index/sweep_trial labels; not counted\n";
      continue;
    }
    run.state = m.state();
    run.summary = m.summary();
    const bool ended = m.state() == v1::Mission::SUCCEEDED || m.state() == v1::Mission::FAILED ||
                       m.state() == v1::Mission::CANCELLED;
    if (!ended) ++unfinished;
    if (ended) {
      std::string csv;
      if (DownloadArtifactBytes(*stub, m.name(), v1::METRICS_CSV, &csv).ok()) run.metrics = mission::ParseMetricsCsv(csv);
      if (m.start_time().seconds() > 0 && (first_start_s == 0 || m.start_time().seconds() < first_start_s)) {
        first_start_s = m.start_time().seconds();
      }
      last_end_s = std::max<int64_t>(last_end_s, m.end_time().seconds());
      mission_wall_s += m.summary().wall_time_s();
    }
    by_point_trial[{run.point, run.trial}] = m.name();
    runs.push_back(std::move(run));
  }
  // ICP fitness of each mission's cloud against the reference point's cloud of the same trial
  // (the thesis compares against the double helix's cloud, 5.3.1).
  std::string reference;
  for (const v1::Mission& m : *missions) {
    if (auto it = m.labels().find("sweep_icp_reference"); it != m.labels().end()) reference = it->second;
  }
  if (!reference.empty()) {
    for (SweepRun& run : runs) {
      auto ref = by_point_trial.find({reference, run.trial});
      if (run.point == reference || ref == by_point_trial.end() || run.state != v1::Mission::SUCCEEDED) continue;
      v1::CompareMissionsRequest request;
      request.set_name(by_point_trial[{run.point, run.trial}]);
      request.set_reference_name(ref->second);
      v1::CompareMissionsResponse response;
      const grpc::Status status = stub->CompareMissions(UnaryContext(args.remote).get(), request, &response);
      if (status.ok()) run.icp_fitness = response.icp_fitness();
    }
  }

  const std::string table = SweepTableMarkdown(runs);
  const std::string json = SweepReportJson(runs);
  if (!args.out_dir.empty()) {
    const fs::path out(args.out_dir);
    std::error_code error;
    fs::create_directories(out, error);
    std::string markdown = absl::StrCat("# sweep ", args.sweep_id, "\n\n", table);
    if (!reference.empty()) absl::StrAppend(&markdown, "\nICP fitness: against point '", reference, "', same trial.\n");
    for (const auto& [name, bytes] : {std::pair<const char*, std::string>{"report.md", markdown},
                                      {"report.csv", SweepRunsCsv(runs)},
                                      {"report.json", json},
                                      {"report.svg", SweepPlotSvg(runs)}}) {
      if (absl::Status s = mission::WriteFileAtomically(out / name, bytes); !s.ok()) {
        std::cerr << "uavrecon: sweep report: " << s.message() << "\n";
        return kExitError;
      }
    }
  }
  if (args.json) {
    std::cout << json;
  } else {
    std::cout << table;
    if (!reference.empty()) std::cout << "ICP fitness: against point '" << reference << "', same trial\n";
  }
  // Imported missions start and end at their import, so the span only means something for
  // missions the server ran; their own wall times add up wherever they ran.
  std::cerr << absl::StrFormat(
      "sweep %s: %d missions, %d not ended yet; on this server first start to last end %d s; the ended missions' "
      "own wall time %.0f s in all%s\n",
      args.sweep_id, runs.size(), unfinished, std::max<int64_t>(0, last_end_s - first_start_s), mission_wall_s,
      args.out_dir.empty() ? "" : absl::StrCat("; files in ", args.out_dir));
  return kExitOk;
}

}  // namespace

void AddSweepCommands(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sweep = app.add_subcommand("sweep", "Parameter sweeps: many missions from one sweep file");
  sweep->require_subcommand(1);

  CLI::App* count = sweep->add_subcommand("count", "Print the number of missions a sweep makes");
  count->add_option("sweep", args->sweep_path, "Sweep file (JSON)")->required();
  count->add_option("--trials", args->trials, "Trials per point instead of the file's")->check(CLI::Range(1, 100));
  count->callback([args, exit_code] { *exit_code = Count(*args); });

  CLI::App* expand = sweep->add_subcommand("expand", "List the missions a sweep makes");
  expand->add_option("sweep", args->sweep_path, "Sweep file (JSON)")->required();
  expand->add_option("--trials", args->trials, "Trials per point instead of the file's")->check(CLI::Range(1, 100));
  expand->add_option("--sweep-id", args->sweep_id, "Sweep id (default: the file's name)");
  expand->add_flag("--json", args->json, "Print JSON");
  expand->callback([args, exit_code] { *exit_code = Expand(*args); });

  CLI::App* submit = sweep->add_subcommand("submit", "Create a sweep's missions on a server (re-runnable)");
  submit->add_option("sweep", args->sweep_path, "Sweep file (JSON)")->required();
  submit->add_option("--trials", args->trials, "Trials per point instead of the file's")->check(CLI::Range(1, 100));
  submit->add_option("--sweep-id", args->sweep_id, "Sweep id (default: the file's name)");
  AddRemoteOptions(submit, &args->remote);
  submit->callback([args, exit_code] { *exit_code = Submit(*args); });

  CLI::App* run_index = sweep->add_subcommand("run-index", "Run one mission of a sweep embedded (one cluster task)");
  run_index->add_option("sweep", args->sweep_path, "Sweep file (JSON)")->required();
  run_index->add_option("--trials", args->trials, "Trials per point instead of the file's")->check(CLI::Range(1, 100));
  run_index->add_option("--index", args->index, "Mission index, 0-based ($SLURM_ARRAY_TASK_ID, $JOB_COMPLETION_INDEX)")
      ->required();
  run_index->add_option("--out", args->out_dir, "Folder that receives <mission id>/")->required();
  run_index->add_option("--sweep-id", args->sweep_id, "Sweep id (default: the file's name)");
  run_index->add_flag("--json", args->json, "Print the summary as JSON on stdout");
  run_index->add_option("--threads", args->threads,
                        "1 (one core per task), or 2 to pipeline rendering and SLAM (same results)")
      ->check(CLI::Range(1, 2))
      ->capture_default_str();
  run_index->callback([args, exit_code] { *exit_code = RunIndex(*args); });

  CLI::App* report = sweep->add_subcommand("report", "Mean ± std per point of a sweep's missions on a server");
  report->add_option("sweep_id", args->sweep_id, "Sweep id (the missions' sweep label)")->required();
  report->add_option("--out", args->out_dir, "Also write report.md, report.csv, report.json, report.svg here");
  AddRemoteOptions(report, &args->remote);
  report->callback([args, exit_code] {
    SweepArgs copy = *args;
    copy.json = args->remote.json;
    *exit_code = Report(copy);
  });
}

}  // namespace uavrecon::client
