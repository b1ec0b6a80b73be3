// The remote subcommands of `uavrecon`, talking to uavrecon-server over gRPC:
//   submit SPEC [--id ID] [--label K=V]... [--upload FILE]... [--watch]
//   watch ID [--after N]    get ID    list [--state S] [--label K=V] [--limit N]
//   cancel ID    delete ID    fetch ID [--artifact KIND] -o FILE
// (`compare` of two stored missions lives in compare_command.h with the local compare.)
// Data goes to stdout (tables, or JSON with --json), progress and errors to stderr. Exit
// codes: exit_codes.h; `watch` and `submit --watch` exit 3 when the mission did not succeed.
#ifndef UAVRECON_CLIENT_REMOTE_COMMANDS_H_
#define UAVRECON_CLIENT_REMOTE_COMMANDS_H_

#include <string>

#include "CLI/CLI.hpp"
#include "client/remote_connection.h"

namespace uavrecon::client {

void AddRemoteCommands(CLI::App& app, int* exit_code);

// Follows a mission's events to its end with a progress display (or one JSON line per event
// with options.json). Returns the exit code.
int FollowMission(uavrecon::v1::ReconService::Stub& stub, const RemoteOptions& options, const std::string& name,
                  int64_t after_sequence);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_REMOTE_COMMANDS_H_
