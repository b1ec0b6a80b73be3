// The `uavrecon` command line: local tools (spec, render, run, compare, export-sequence) and
// remote calls to uavrecon-server (submit, watch, get, list, cancel, delete, fetch, compare, health, import) and parameter sweeps.
#include <iostream>

#include "CLI/CLI.hpp"
#include "client/exit_codes.h"
#include "client/experiment_command.h"
#include "client/export_command.h"
#include "client/health_command.h"
#include "client/import_command.h"
#include "client/compare_command.h"
#include "client/evaluate_command.h"
#include "client/remote_commands.h"
#include "client/render_command.h"
#include "client/run_command.h"
#include "client/mesh_command.h"
#include "client/spec_command.h"
#include "client/sweep_commands.h"
#include "sim/numerics/numerics_mode.h"

int main(int argc, char** argv) {
  // Missions run here (run, experiment, sweep run-index) give the same bytes on every x86-64
  // CPU only with glibc's portable math functions (docs/determinism.md); may restart once.
  if (absl::Status numerics = uavrecon::numerics::ConfigureProcessNumerics(argv); !numerics.ok()) {
    std::cerr << "uavrecon: " << (numerics.code() == absl::StatusCode::kInvalidArgument ? "" : "warning: ")
              << numerics.message() << "\n";
    if (numerics.code() == absl::StatusCode::kInvalidArgument) return uavrecon::client::kExitBadInput;
  }
  CLI::App app{"uavrecon: autonomous 3D reconstruction with a simulated fully-actuated drone"};
  app.require_subcommand(1);
  int exit_code = uavrecon::client::kExitOk;
  uavrecon::client::AddSpecCommand(app, &exit_code);
  uavrecon::client::AddMeshCommand(app, &exit_code);
  uavrecon::client::AddRenderCommand(app, &exit_code);
  uavrecon::client::AddRunCommand(app, &exit_code);
  uavrecon::client::AddCompareCommand(app, &exit_code);
  uavrecon::client::AddEvaluateCommand(app, &exit_code);
  uavrecon::client::AddExportCommand(app, &exit_code);
  uavrecon::client::AddExperimentCommand(app, &exit_code);
  uavrecon::client::AddRemoteCommands(app, &exit_code);
  uavrecon::client::AddHealthCommand(app, &exit_code);
  uavrecon::client::AddImportCommand(app, &exit_code);
  uavrecon::client::AddSweepCommands(app, &exit_code);
  uavrecon::client::AddGlobalRemoteOptions(app);  // after the subcommands: it forwards to them
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : uavrecon::client::kExitBadInput;
  }
  return exit_code;
}
