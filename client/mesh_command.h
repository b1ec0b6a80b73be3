// `uavrecon mesh revolve`: writes an object made by revolving a profile about z as an OBJ file
// without normals or texture coordinates, the way a user's own mesh often comes (issue 18).
//
//   uavrecon mesh revolve --out FILE [--profile "r,z r,z ..."] [--segments N]
//     without --profile: the issue-18 test object (3.4 m, overhang, narrow top); exit 0, or
//     2 naming the bad profile point, or 1 when FILE cannot be written
#ifndef UAVRECON_CLIENT_MESH_COMMAND_H_
#define UAVRECON_CLIENT_MESH_COMMAND_H_

#include "CLI/CLI.hpp"
#include "client/exit_codes.h"

namespace uavrecon::client {

// Registers the `mesh` subcommand on `app`; its action stores its exit code in `*exit_code`.
void AddMeshCommand(CLI::App& app, int* exit_code);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_MESH_COMMAND_H_
