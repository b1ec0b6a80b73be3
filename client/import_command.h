// `uavrecon import DIR... [--server ADDR]`: loads result folders (from `uavrecon run`,
// `experiment`, or `sweep run-index` on a cluster) into a running server over the ImportMission
// RPC, so its viewer, List, Compare and `sweep report` see them. The mission id is the folder's
// name (sim/mission/result_folder.h), the labels come from labels.json. An id that is already
// there is reported and skipped (exit 0 when every folder is either imported or already there);
// an unreadable folder is exit 2 after the others are imported.
#ifndef UAVRECON_CLIENT_IMPORT_COMMAND_H_
#define UAVRECON_CLIENT_IMPORT_COMMAND_H_

#include "CLI/CLI.hpp"

namespace uavrecon::client {

void AddImportCommand(CLI::App& app, int* exit_code);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_IMPORT_COMMAND_H_
