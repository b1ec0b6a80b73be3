// `uavrecon run --spec F --out DIR [--planner helix|double-helix|nbv|nbv-plus|coverage|
// known-model|external] [--planner-command CMD | --planner-listen 127.0.0.1:PORT] [--seed N]
// [--json]`: runs one mission embedded (no server); an EXTERNAL planner is started as CMD or
// awaited on the port (external_planner_host.h). Progress goes to stderr: a live line when
// stderr is a terminal, one line per sim-minute otherwise. Writes the result files of
// sim/mission/result_files.h into DIR. Exit 0 on success, 3 when the mission failed or was
// cancelled, 2 on bad input.
#ifndef UAVRECON_CLIENT_RUN_COMMAND_H_
#define UAVRECON_CLIENT_RUN_COMMAND_H_

#include <filesystem>
#include <map>
#include <string>

#include "CLI/CLI.hpp"
#include "client/external_planner_host.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::client {

void AddRunCommand(CLI::App& app, int* exit_code);

// `run`'s default for --threads: 2 (the render/SLAM pipeline) on a machine with two or more
// cores, else 1. Results do not depend on it (mission::RunOptions::threads).
int DefaultMissionThreads();

// What `run` does after loading its spec, shared with `sweep run-index`: runs `spec` embedded
// (relative files resolve against `base_dir`) with the progress display on stderr, writes the
// result files, spec.json and, when `labels` is not empty, labels.json into `out_dir`, prints
// the summary (as JSON on stdout with `json`). `threads` is mission::RunOptions::threads.
// Returns the exit code (0, 3 failed, 2 bad input).
// EXTERNAL specs fly the planner `external` names (external_planner_host.h).
int RunMissionIntoFolder(const uavrecon::v1::MissionSpec& spec, const std::filesystem::path& base_dir,
                         const std::filesystem::path& out_dir, bool json,
                         const std::map<std::string, std::string>& labels = {}, int threads = 1,
                         const ExternalPlannerArgs& external = {});

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_RUN_COMMAND_H_
