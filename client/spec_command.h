// `uavrecon spec ...`: print the default mission spec, validate a spec file.
//
//   uavrecon spec default          prints the default spec as JSON on stdout, exit 0
//   uavrecon spec validate FILE    FILE or "-" for stdin; prints the filled spec and exits 0,
//                                  or prints every problem on stderr and exits 2
#ifndef UAVRECON_CLIENT_SPEC_COMMAND_H_
#define UAVRECON_CLIENT_SPEC_COMMAND_H_

#include "CLI/CLI.hpp"
#include "client/exit_codes.h"

namespace uavrecon::client {

// Registers the `spec` subcommand on `app`; the chosen action stores its exit code in
// `*exit_code` (which must outlive `app`).
void AddSpecCommand(CLI::App& app, int* exit_code);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_SPEC_COMMAND_H_
