#include "server/auth/call_authorization.h"

namespace uavrecon::server::auth {

absl::Status AuthorizeCall(const TokenTable* tokens, const grpc::ServerContextBase& context,
                           Access needed) {
  if (tokens == nullptr) return absl::OkStatus();
  const auto& metadata = context.client_metadata();
  const auto found = metadata.find("authorization");
  const absl::string_view credential =
      found == metadata.end() ? absl::string_view()
                              : absl::string_view(found->second.data(), found->second.size());
  return tokens->Authorize(credential, needed);
}

}  // namespace uavrecon::server::auth
