// The bearer token of a gRPC call checked against a TokenTable: the one place both gRPC
// services (ReconService, PlannerLink) read the `authorization` metadata.
#ifndef UAVRECON_SERVER_AUTH_CALL_AUTHORIZATION_H_
#define UAVRECON_SERVER_AUTH_CALL_AUTHORIZATION_H_

#include <grpcpp/server_context.h>

#include "absl/status/status.h"
#include "server/auth/token_table.h"

namespace uavrecon::server::auth {

// OK when `tokens` is null (the server has no tokens) or the call's `authorization` metadata
// holds a token of `tokens` that grants `needed`; otherwise TokenTable::Authorize's error.
absl::Status AuthorizeCall(const TokenTable* tokens, const grpc::ServerContextBase& context,
                           Access needed);

}  // namespace uavrecon::server::auth

#endif  // UAVRECON_SERVER_AUTH_CALL_AUTHORIZATION_H_
