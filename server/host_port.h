// "HOST:PORT" addresses of the server's listeners (gRPC, HTTP), checked one way for both.
#ifndef UAVRECON_SERVER_HOST_PORT_H_
#define UAVRECON_SERVER_HOST_PORT_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace uavrecon::server {

struct HostPort {
  std::string host;  // as given: a name, an IPv4 address or a bracketed IPv6 address ("[::1]")
  int port = 0;      // 0..65535; 0 asks the system for a free port
};

// Splits `address` at its last ':'. INVALID_ARGUMENT naming `field` and the value when there
// is no ':', the host is empty or the port is not a number in 0..65535.
absl::StatusOr<HostPort> ParseHostPort(absl::string_view field, absl::string_view address);

// True for "localhost", 127.0.0.0/8 and "[::1]" / "::1": names only this machine reaches.
// Wildcards (0.0.0.0, [::], "") and every other name are not loopback.
bool IsLoopbackHost(absl::string_view host);

// The problem of serving `address` (the value of `field`) without tokens: "" when it is a
// loopback address, when `has_tokens`, or when `insecure` says so explicitly.
std::string ExposureProblem(absl::string_view field, const HostPort& address, bool has_tokens,
                            bool insecure);

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_HOST_PORT_H_
