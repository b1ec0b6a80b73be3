// `uavrecon compare A B`: two missions side by side, with the thesis's ICP fitness of A's cloud
// against B's (B is the reference, as the helix cloud is in the thesis's Tables 5.4 and 5.9).
// When A and B are both folders they are result folders of `uavrecon run`, compared here;
// otherwise they are ids of missions stored on the server (--server), compared there.
// Exit 0; 2 when a folder or file cannot be read; remote errors as in remote_connection.h.
#ifndef UAVRECON_CLIENT_COMPARE_COMMAND_H_
#define UAVRECON_CLIENT_COMPARE_COMMAND_H_

#include "CLI/CLI.hpp"

namespace uavrecon::client {

void AddCompareCommand(CLI::App& app, int* exit_code);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_COMPARE_COMMAND_H_
