#include "client/import_command.h"

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "client/exit_codes.h"
#include "client/remote_connection.h"
#include "sim/mission/result_folder.h"

namespace uavrecon::client {
namespace {
namespace v1 = ::uavrecon::v1;

struct ImportArgs {
  std::vector<std::string> dirs;
  RemoteOptions remote;
};

int Import(const ImportArgs& args) {
  auto stub = Connect(args.remote);
  int exit_code = kExitOk;
  int imported = 0, existing = 0;
  for (const std::string& dir : args.dirs) {
    absl::StatusOr<mission::ResultFolder> folder = mission::ReadResultFolder(dir);
    if (!folder.ok()) {
      std::cerr << "uavrecon: import " << dir << ": " << folder.status().message() << "\n";
      exit_code = kExitBadInput;
      continue;
    }
    v1::ImportMissionRequest request;
    request.set_mission_id(mission::MissionIdForResultFolder(dir));
    if (folder->spec.has_value()) *request.mutable_spec() = *folder->spec;
    for (const auto& [key, value] : folder->labels) (*request.mutable_labels())[key] = value;
    for (const auto& [kind, bytes] : folder->files) {
      v1::ImportedArtifact* artifact = request.add_artifacts();
      artifact->set_kind(kind);
      artifact->set_content(bytes);
    }
    v1::Mission mission;
    const grpc::Status status = stub->ImportMission(UnaryContext(args.remote).get(), request, &mission);
    if (status.ok()) {
      ++imported;
      std::cout << mission.name() << " " << v1::Mission::State_Name(mission.state()) << "\n";
    } else if (status.error_code() == grpc::StatusCode::ALREADY_EXISTS) {
      ++existing;
      std::cerr << "uavrecon: import " << dir << ": " << status.error_message() << " (kept as it is)\n";
    } else {
      const int code = ReportRpcError(args.remote, "import " + dir, status);
      if (code == kExitServerUnreachable) return code;
      exit_code = code;
    }
  }
  std::cerr << "uavrecon: imported " << imported << " of " << args.dirs.size() << " folders"
            << (existing > 0 ? ", " + std::to_string(existing) + " already there" : "") << "\n";
  return exit_code;
}

}  // namespace

void AddImportCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* command = app.add_subcommand("import", "Load result folders into a running server (ImportMission)");
  command->add_option("dirs", args->dirs, "Result folders (each with summary.json and cloud.ply)")->required();
  AddRemoteOptions(command, &args->remote);
  command->callback([args, exit_code] { *exit_code = Import(*args); });
}

}  // namespace uavrecon::client
