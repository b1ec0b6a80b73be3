// `uavrecon experiment thesis --out DIR [--spec BASE] [--seeds 5] [--jobs 2]`: the thesis's
// comparison in one command. For each seed 1..N it runs the helix baseline (Table 5.1), the
// proposed density-NBV method (Table 5.3) and NBV+, embedded, J missions at a time; writes each
// result folder under DIR/<strategy>/seed-<n>/, computes the ICP fitness of every cloud against
// the helix cloud of the same seed (thesis 2.4, as in Tables 5.4 and 5.9), and writes
// DIR/table.md (mean ± std per strategy), DIR/runs.csv (one row per mission) and
// DIR/points_recall.svg. Exit 0 when every mission ran (failed missions are counted in the
// table), 2 on bad input. --report-only flies nothing and rebuilds the report from the folders
// already in DIR (an interrupted run keeps every mission it finished).
#ifndef UAVRECON_CLIENT_EXPERIMENT_COMMAND_H_
#define UAVRECON_CLIENT_EXPERIMENT_COMMAND_H_

#include "CLI/CLI.hpp"

namespace uavrecon::client {

void AddExperimentCommand(CLI::App& app, int* exit_code);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_EXPERIMENT_COMMAND_H_
