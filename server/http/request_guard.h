// What the HTTP face checks before any route runs, so that a web page the user happens to
// open cannot drive a server on their machine (docs/service.md, "Security"):
//
// - DNS rebinding: the Host header must name this server. A server bound to a specific
//   address accepts the loopback names, that address and `allowed_hosts`; a server bound to a
//   wildcard (0.0.0.0, ::) cannot know its names, so it accepts any Host unless
//   `allowed_hosts` lists them. "*" in `allowed_hosts` accepts any.
// - Cross-site requests: a request that changes state (POST, PUT, PATCH, DELETE) with an
//   Origin header must come from the server's own origin, and a POST must say
//   `Content-Type: application/json`. A browser sends that type cross-site only after a CORS
//   preflight, which this server never grants; a form or `fetch(..., {mode: 'no-cors'})` can
//   only send text/plain, form or multipart bodies.
#ifndef UAVRECON_SERVER_HTTP_REQUEST_GUARD_H_
#define UAVRECON_SERVER_HTTP_REQUEST_GUARD_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "server/auth/token_table.h"

namespace uavrecon::server::http {

struct RequestGuardOptions {
  std::string bound_host;                  // the host part of the listening address
  std::vector<std::string> allowed_hosts;  // host names (no port) besides the loopback names
};

struct Refusal {
  int http_status;      // 403 or 415
  std::string message;  // says what was refused and what to send instead
};

// nullopt when the request may proceed. Header values are as received ("" when absent).
std::optional<Refusal> CheckRequest(absl::string_view method, absl::string_view host_header,
                                    absl::string_view origin_header, absl::string_view content_type,
                                    const RequestGuardOptions& options);

// What a request needs when the server has tokens: nullopt for the public ones (GET or HEAD
// of /healthz and of the viewer's files, which hold no data, so that the viewer can load and
// ask for a token); kRead for every other GET or HEAD and for POST /api/v1/compare (it only
// reads); kFull for every other request.
std::optional<auth::Access> AccessNeeded(absl::string_view method, absl::string_view path);

// The bearer credential of a request, as "Bearer TOKEN" for auth::TokenTable::Authorize: the
// Authorization header; for a GET of an event stream without one, the `access_token` query
// parameter (RFC 6750 section 2.3: a browser's EventSource cannot set headers).
std::string CredentialOf(absl::string_view method, absl::string_view path,
                         absl::string_view authorization_header,
                         absl::string_view access_token_param);

}  // namespace uavrecon::server::http

#endif  // UAVRECON_SERVER_HTTP_REQUEST_GUARD_H_
