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

}  // namespace uavrecon::server::http

#endif  // UAVRECON_SERVER_HTTP_REQUEST_GUARD_H_
