// `uavrecon sweep ...`: parameter sweeps (sweep_spec.h) on one machine, a server, or a cluster.
//   (count, expand, submit and run-index take --trials N to override the file's trials)
//   sweep count SWEEP                       the number of missions N (indices 0..N-1)
//   sweep expand SWEEP [--sweep-id ID] [--json]   the missions it makes: index, id, point, trial, seed, settings
//   sweep submit SWEEP [--sweep-id ID]      creates them on a server; ids already there are skipped,
//                                           and a full run queue is waited out, so it can be re-run
//   sweep run-index SWEEP --index I --out DIR [--sweep-id ID]
//                                           runs mission I embedded into DIR/<mission id>/ with
//                                           labels.json (one Slurm array task or Kubernetes pod)
//   sweep report SWEEP_ID [--out DIR]       per-point table from the server's missions labelled
//                                           sweep=SWEEP_ID; DIR/report.md, report.csv, report.json,
//                                           report.svg; --json prints report.json's contents
// Exit codes: exit_codes.h (run-index: 3 when its mission failed).
#ifndef UAVRECON_CLIENT_SWEEP_COMMANDS_H_
#define UAVRECON_CLIENT_SWEEP_COMMANDS_H_

#include "CLI/CLI.hpp"

namespace uavrecon::client {

void AddSweepCommands(CLI::App& app, int* exit_code);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_SWEEP_COMMANDS_H_
