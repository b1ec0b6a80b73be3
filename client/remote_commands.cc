#include "client/remote_commands.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/time/time.h"
#include "client/exit_codes.h"
#include "client/progress_printer.h"
#include "client/spec_loading.h"
#include "proto/artifact_kinds.h"
#include "proto/json.h"
#include "sim/mission/result_files.h"

namespace uavrecon::client {
namespace {
namespace v1 = ::uavrecon::v1;

// Prints `message` as one line of the API's JSON. False, with the reason on stderr, when
// protobuf cannot print it.
bool PrintJson(const google::protobuf::Message& message) {
  absl::StatusOr<std::string> json = proto::MessageToJson(message, proto::JsonStyle::kCompact);
  if (!json.ok()) {
    std::cerr << "uavrecon: " << json.status().message() << "\n";
    return false;
  }
  std::cout << *json << "\n" << std::flush;
  return true;
}

std::string FormatTimestamp(const google::protobuf::Timestamp& t) {
  if (t.seconds() == 0 && t.nanos() == 0) return "-";
  return absl::FormatTime("%Y-%m-%d %H:%M:%S", absl::FromUnixSeconds(t.seconds()), absl::UTCTimeZone());
}

std::string MissionId(const std::string& name) { return name.substr(name.find('/') + 1); }

// K=V pairs from repeated --label options; INVALID_ARGUMENT-style message on a bad one.
bool ParseLabels(const std::vector<std::string>& pairs, std::map<std::string, std::string>* labels) {
  for (const std::string& pair : pairs) {
    const size_t equals = pair.find('=');
    if (equals == std::string::npos || equals == 0) {
      std::cerr << "uavrecon: --label '" << pair << "' must be KEY=VALUE\n";
      return false;
    }
    (*labels)[pair.substr(0, equals)] = pair.substr(equals + 1);
  }
  return true;
}

void PrintMission(const v1::Mission& m) {
  const v1::MissionSummary& s = m.summary();
  std::cout << absl::StrFormat("name:        %s\nstate:       %s\ndisplay:     %s\nstrategy:    %s\nseed:        %d\n",
                               m.name(), v1::Mission::State_Name(m.state()), m.spec().display_name(),
                               v1::PlannerStrategy_Name(m.spec().planner().strategy()), m.spec().seed());
  std::cout << absl::StrFormat("created:     %s\nstarted:     %s\nended:       %s\nattempts:    %d\n",
                               FormatTimestamp(m.create_time()), FormatTimestamp(m.start_time()),
                               FormatTimestamp(m.end_time()), m.attempt_count());
  for (const auto& [key, value] : m.labels()) std::cout << "label:       " << key << "=" << value << "\n";
  if (!m.error().empty()) std::cout << "error:       " << m.error() << "\n";
  if (m.has_summary()) {
    std::cout << absl::StrFormat(
        "result:      %s after %.1f s sim (%.1f s wall, RTF %.2f)\npoints:      %d\n"
        "recall:      %.1f%%  precision %.1f%%  F %.3f\nATE:         %.3f m (aligned %.3f m)\n"
        "path:        %.1f m, %d NBVs, %d keyframes\n",
        v1::TerminationReason_Name(s.termination_reason()), s.sim_time_s(), s.wall_time_s(), s.real_time_factor(),
        s.map_points(), 100 * s.recall(), 100 * s.precision(), s.f_score(), s.ate_rmse_m(), s.ate_rmse_aligned_m(),
        s.path_length_m(), s.nbv_count(), s.keyframes());
  }
}

int Submit(const RemoteOptions& options, const std::string& spec_path, const std::string& id,
           const std::vector<std::string>& label_pairs, const std::vector<std::string>& uploads, bool watch) {
  SpecOverrides overrides;
  overrides.files_are_remote = true;
  auto spec = LoadSpecWithOverrides(spec_path, overrides);
  if (!spec.ok()) {
    std::cerr << spec.status().message() << "\n";
    return kExitBadInput;
  }
  v1::CreateMissionRequest request;
  *request.mutable_mission()->mutable_spec() = *spec;
  request.set_mission_id(id);
  std::map<std::string, std::string> labels;
  if (!ParseLabels(label_pairs, &labels)) return kExitBadInput;
  for (const auto& [key, value] : labels) (*request.mutable_mission()->mutable_labels())[key] = value;
  for (const std::string& path : uploads) {
    std::ifstream file(path, std::ios::binary);
    if (!file) {
      std::cerr << "uavrecon: --upload: cannot read " << path << "\n";
      return kExitBadInput;
    }
    std::ostringstream bytes;
    bytes << file.rdbuf();
    auto* asset = request.add_assets();
    asset->set_name(std::filesystem::path(path).filename().string());
    asset->set_content(bytes.str());
  }
  // A retry after a lost reply must not create a second mission (AIP-155).
  request.set_request_id(absl::StrFormat("cli-%x-%x", absl::ToUnixNanos(absl::Now()), ::getpid()));
  auto stub = Connect(options);
  v1::Mission mission;
  const grpc::Status status = stub->CreateMission(UnaryContext(options).get(), request, &mission);
  if (!status.ok()) return ReportRpcError(options, "submit", status);
  if (options.json && !watch) {
    if (!PrintJson(mission)) return kExitError;
  } else {
    std::cout << mission.name() << "\n";
  }
  if (!watch) return kExitOk;
  return FollowMission(*stub, options, mission.name(), 0);
}

int Get(const RemoteOptions& options, const std::string& id) {
  auto stub = Connect(options);
  v1::GetMissionRequest request;
  request.set_name(MissionName(id));
  v1::Mission mission;
  const grpc::Status status = stub->GetMission(UnaryContext(options).get(), request, &mission);
  if (!status.ok()) return ReportRpcError(options, "get", status);
  if (options.json) {
    if (!PrintJson(mission)) return kExitError;
  } else {
    PrintMission(mission);
  }
  return kExitOk;
}

int List(const RemoteOptions& options, const std::string& state, const std::vector<std::string>& label_pairs,
         int limit) {
  std::vector<std::string> terms;
  if (!state.empty()) terms.push_back(absl::StrCat("state=", state));
  std::map<std::string, std::string> labels;
  if (!ParseLabels(label_pairs, &labels)) return kExitBadInput;
  for (const auto& [key, value] : labels) terms.push_back(absl::StrCat("labels.", key, "=", value));
  auto stub = Connect(options);
  std::vector<v1::Mission> missions;
  std::string token;
  do {
    v1::ListMissionsRequest request;
    request.set_filter(absl::StrJoin(terms, " AND "));
    request.set_page_size(std::min(limit - static_cast<int>(missions.size()), 500));
    request.set_page_token(token);
    v1::ListMissionsResponse response;
    const grpc::Status status = stub->ListMissions(UnaryContext(options).get(), request, &response);
    if (!status.ok()) return ReportRpcError(options, "list", status);
    for (const auto& m : response.missions()) missions.push_back(m);
    token = response.next_page_token();
  } while (!token.empty() && static_cast<int>(missions.size()) < limit);
  if (options.json) {
    v1::ListMissionsResponse all;
    for (const auto& m : missions) *all.add_missions() = m;
    if (!PrintJson(all)) return kExitError;
    return kExitOk;
  }
  std::cout << absl::StrFormat("%-24s %-10s %-19s %-17s %8s %7s  %s\n", "ID", "STATE", "CREATED", "STRATEGY", "POINTS",
                               "RECALL", "NAME");
  for (const v1::Mission& m : missions) {
    const bool ended = m.has_summary();
    std::cout << absl::StrFormat("%-24s %-10s %-19s %-17s %8s %7s  %s\n", MissionId(m.name()),
                                 v1::Mission::State_Name(m.state()), FormatTimestamp(m.create_time()),
                                 v1::PlannerStrategy_Name(m.spec().planner().strategy()),
                                 ended ? absl::StrCat(m.summary().map_points()) : "-",
                                 ended ? absl::StrFormat("%.1f%%", 100 * m.summary().recall()) : "-",
                                 m.spec().display_name());
  }
  return kExitOk;
}

int Cancel(const RemoteOptions& options, const std::string& id) {
  auto stub = Connect(options);
  v1::CancelMissionRequest request;
  request.set_name(MissionName(id));
  v1::Mission mission;
  const grpc::Status status = stub->CancelMission(UnaryContext(options).get(), request, &mission);
  if (!status.ok()) return ReportRpcError(options, "cancel", status);
  if (options.json) {
    if (!PrintJson(mission)) return kExitError;
  } else {
    std::cerr << mission.name() << ": "
              << (mission.state() == v1::Mission::CANCELLED ? "cancelled" : "cancelling (it stops within one camera frame)")
              << "\n";
  }
  return kExitOk;
}

int Delete(const RemoteOptions& options, const std::string& id) {
  auto stub = Connect(options);
  v1::DeleteMissionRequest request;
  request.set_name(MissionName(id));
  v1::DeleteMissionResponse response;
  const grpc::Status status = stub->DeleteMission(UnaryContext(options).get(), request, &response);
  if (!status.ok()) return ReportRpcError(options, "delete", status);
  std::cerr << request.name() << ": deleted\n";
  return kExitOk;
}

// `fetch --artifact` names a result file without its extension ("cloud", "trajectory_est").
std::string ArtifactStem(const proto::ArtifactFile& file) {
  return std::filesystem::path(file.file_name).stem().string();
}

std::string ArtifactStemList() {
  return absl::StrJoin(proto::ArtifactFiles(), ", ",
                       [](std::string* out, const proto::ArtifactFile& file) { out->append(ArtifactStem(file)); });
}

int Fetch(const RemoteOptions& options, const std::string& id, const std::string& artifact, const std::string& out) {
  std::optional<v1::ArtifactKind> kind;
  for (const proto::ArtifactFile& file : proto::ArtifactFiles()) {
    if (ArtifactStem(file) == artifact) kind = file.kind;
  }
  if (!kind.has_value()) {
    std::cerr << "uavrecon: --artifact must be one of " << ArtifactStemList() << ", got '" << artifact << "'\n";
    return kExitBadInput;
  }
  auto stub = Connect(options);
  const std::string name = MissionName(id);
  std::string bytes, sha256;
  const grpc::Status status = DownloadArtifactBytes(*stub, name, *kind, &bytes, &sha256);
  if (!status.ok()) return ReportRpcError(options, "fetch", status);
  if (absl::Status written = mission::WriteFileAtomically(out, bytes); !written.ok()) {
    std::cerr << "uavrecon: fetch: " << written.message() << "\n";
    return kExitError;
  }
  std::cerr << absl::StrFormat("%s: %s, %d bytes, sha256 %s -> %s\n", name, artifact, bytes.size(), sha256, out);
  return kExitOk;
}

}  // namespace

int FollowMission(v1::ReconService::Stub& stub, const RemoteOptions& options, const std::string& name,
                  int64_t after_sequence) {
  grpc::ClientContext context;  // a watch may last as long as the mission: no deadline
  v1::WatchMissionRequest request;
  request.set_name(name);
  request.set_after_sequence(after_sequence);
  auto reader = stub.WatchMission(&context, request);
  ProgressPrinter progress;
  v1::MissionEvent event;
  v1::MissionCompletion completion;
  bool completed = false;
  while (reader->Read(&event)) {
    if (options.json) {
      if (!PrintJson(event)) return kExitError;
    } else {
      progress.OnEvent(event);
    }
    if (event.has_completion()) {
      completion = event.completion();
      completed = true;
    }
  }
  if (!options.json) progress.Finish();
  const grpc::Status status = reader->Finish();
  if (!status.ok()) return ReportRpcError(options, "watch", status);
  if (!completed) {
    std::cerr << "uavrecon: watch: the stream ended before the mission did\n";
    return kExitError;
  }
  if (!options.json) {
    const v1::MissionSummary& s = completion.summary();
    std::cerr << absl::StrFormat("%s %s: %s after %.1f s sim: %d points, recall %.1f%%, precision %.1f%%%s\n", name,
                                 v1::Mission::State_Name(completion.state()),
                                 v1::TerminationReason_Name(s.termination_reason()), s.sim_time_s(), s.map_points(),
                                 100 * s.recall(), 100 * s.precision(),
                                 completion.error().empty() ? "" : absl::StrCat(" (", completion.error(), ")"));
  }
  return completion.state() == v1::Mission::SUCCEEDED ? kExitOk : kExitMissionFailed;
}

void AddRemoteCommands(CLI::App& app, int* exit_code) {
  struct Args {
    RemoteOptions remote;
    std::string id, spec_path, state, artifact = "cloud", out;
    std::vector<std::string> labels, uploads;
    bool watch = false;
    int limit = 50;
    int64_t after = 0;
  };
  auto args = std::make_shared<Args>();
  const std::string remote_note = " (on uavrecon-server)";

  CLI::App* submit = app.add_subcommand("submit", "Submit a mission spec to the server" + remote_note);
  submit->add_option("spec", args->spec_path, "Mission spec JSON (- for stdin); file paths name the server's "
                                              "--assets-dir files or --upload ones")->required();
  submit->add_option("--id", args->id, "Mission id (a-z, 0-9, '-'); default: generated");
  submit->add_option("--label", args->labels, "KEY=VALUE label (repeatable), e.g. sweep=s1");
  submit->add_option("--upload", args->uploads, "A local mesh or texture to send with the spec (repeatable); "
                                                "the spec names it by its file name")->check(CLI::ExistingFile);
  submit->add_flag("--watch", args->watch, "Follow the mission to its end");
  AddRemoteOptions(submit, &args->remote);
  submit->callback([=] { *exit_code = Submit(args->remote, args->spec_path, args->id, args->labels, args->uploads, args->watch); });

  CLI::App* watch = app.add_subcommand("watch", "Follow a mission's progress to its end" + remote_note);
  watch->add_option("id", args->id, "Mission id or missions/ID")->required();
  watch->add_option("--after", args->after, "Only events after this sequence number");
  AddRemoteOptions(watch, &args->remote);
  watch->callback([=] {
    auto stub = Connect(args->remote);
    *exit_code = FollowMission(*stub, args->remote, MissionName(args->id), args->after);
  });

  CLI::App* get = app.add_subcommand("get", "Show one mission" + remote_note);
  get->add_option("id", args->id, "Mission id or missions/ID")->required();
  AddRemoteOptions(get, &args->remote);
  get->callback([=] { *exit_code = Get(args->remote, args->id); });

  CLI::App* list = app.add_subcommand("list", "List missions, newest first" + remote_note);
  list->add_option("--state", args->state, "Only this state")
      ->check(CLI::IsMember({"PENDING", "RUNNING", "SUCCEEDED", "FAILED", "CANCELLED"}));
  list->add_option("--label", args->labels, "Only missions with KEY=VALUE (repeatable)");
  list->add_option("--limit", args->limit, "At most this many")->check(CLI::PositiveNumber)->capture_default_str();
  AddRemoteOptions(list, &args->remote);
  list->callback([=] { *exit_code = List(args->remote, args->state, args->labels, args->limit); });

  CLI::App* cancel = app.add_subcommand("cancel", "Stop a pending or running mission" + remote_note);
  cancel->add_option("id", args->id, "Mission id or missions/ID")->required();
  AddRemoteOptions(cancel, &args->remote);
  cancel->callback([=] { *exit_code = Cancel(args->remote, args->id); });

  CLI::App* remove = app.add_subcommand("delete", "Delete an ended mission and its files" + remote_note);
  remove->add_option("id", args->id, "Mission id or missions/ID")->required();
  AddRemoteOptions(remove, &args->remote);
  remove->callback([=] { *exit_code = Delete(args->remote, args->id); });

  CLI::App* fetch = app.add_subcommand("fetch", "Download a mission's result file" + remote_note);
  fetch->add_option("id", args->id, "Mission id or missions/ID")->required();
  fetch->add_option("--artifact", args->artifact, "Which result file, without its extension: " + ArtifactStemList())
      ->capture_default_str();
  fetch->add_option("-o,--out", args->out, "Where to write it")->required();
  AddRemoteOptions(fetch, &args->remote);
  fetch->callback([=] { *exit_code = Fetch(args->remote, args->id, args->artifact, args->out); });
}

}  // namespace uavrecon::client
