// `uavrecon run --spec F --out DIR [--planner helix|double-helix|nbv|nbv-plus] [--seed N]
// [--json]`: runs one mission embedded (no server). Progress goes to stderr: a live line when
// stderr is a terminal, one line per sim-minute otherwise. Writes the result files of
// sim/mission/result_files.h into DIR. Exit 0 on success, 3 when the mission failed or was
// cancelled, 2 on bad input.
#ifndef UAVRECON_CLIENT_RUN_COMMAND_H_
#define UAVRECON_CLIENT_RUN_COMMAND_H_

#include "CLI/CLI.hpp"

namespace uavrecon::client {

void AddRunCommand(CLI::App& app, int* exit_code);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_RUN_COMMAND_H_
