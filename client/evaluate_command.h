// `uavrecon evaluate DIR [--bands N] [--base-dir D] [--json]`: re-scores a result folder of
// `uavrecon run` (cloud.ply and spec.json) against the ground truth of its spec, the way the
// mission scored it (sim/mission/cloud_evaluation.h), and says where the cloud is incomplete:
// recall@tau per region of the true surface (sim/eval/region_recall.h: the top, N height bands
// of the sides, undersides). Also prints summary.json's recall when the folder has one, as a
// check. Exit 0; 2 when a file is missing or invalid.
#ifndef UAVRECON_CLIENT_EVALUATE_COMMAND_H_
#define UAVRECON_CLIENT_EVALUATE_COMMAND_H_

#include "CLI/CLI.hpp"

namespace uavrecon::client {

void AddEvaluateCommand(CLI::App& app, int* exit_code);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_EVALUATE_COMMAND_H_
