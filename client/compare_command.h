// `uavrecon compare A B`: two result folders of `uavrecon run` side by side, with the thesis's
// ICP fitness of A's cloud against B's (B is the reference, as the helix cloud is in the
// thesis's Tables 5.4 and 5.9). Exit 0, or 2 when a folder or file cannot be read.
#ifndef UAVRECON_CLIENT_COMPARE_COMMAND_H_
#define UAVRECON_CLIENT_COMPARE_COMMAND_H_

#include "CLI/CLI.hpp"

namespace uavrecon::client {

void AddCompareCommand(CLI::App& app, int* exit_code);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_COMPARE_COMMAND_H_
