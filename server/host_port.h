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

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_HOST_PORT_H_
