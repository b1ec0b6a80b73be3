// `uavrecon health [--server ADDR] [--service NAME]`: asks the server's standard gRPC health
// service (grpc.health.v1.Health/Check) whether it is serving. Used by container health checks
// and scripts that wait for a server. Exit 0 when SERVING; 4 (kExitServerUnreachable) when the
// server cannot be reached, does not answer within --timeout, or answers anything but SERVING.
#ifndef UAVRECON_CLIENT_HEALTH_COMMAND_H_
#define UAVRECON_CLIENT_HEALTH_COMMAND_H_

#include <string>

#include "CLI/CLI.hpp"

namespace uavrecon::client {

void AddHealthCommand(CLI::App& app, int* exit_code);

// The ServingStatus in a serialised grpc.health.v1.HealthCheckResponse: 0 UNKNOWN, 1 SERVING,
// 2 NOT_SERVING, 3 SERVICE_UNKNOWN; -1 when the bytes are not such a message.
int ServingStatusFromResponseBytes(const std::string& bytes);

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_HEALTH_COMMAND_H_
