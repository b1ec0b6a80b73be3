#include "server/host_port.h"

#include <arpa/inet.h>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace uavrecon::server {

absl::StatusOr<HostPort> ParseHostPort(absl::string_view field, absl::string_view address) {
  const size_t colon = address.rfind(':');
  HostPort parsed;
  if (colon == absl::string_view::npos || colon == 0 || !absl::SimpleAtoi(address.substr(colon + 1), &parsed.port) ||
      parsed.port < 0 || parsed.port > 65535) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, " '", address, "' must be HOST:PORT with a port in 0..65535"));
  }
  parsed.host = std::string(address.substr(0, colon));
  return parsed;
}

bool IsLoopbackHost(absl::string_view host) {
  const std::string name = absl::AsciiStrToLower(host);
  if (name == "localhost" || name == "[::1]" || name == "::1") return true;
  in_addr v4{};
  return inet_pton(AF_INET, name.c_str(), &v4) == 1 && (ntohl(v4.s_addr) >> 24) == 127;
}

std::string ExposureProblem(absl::string_view field, const HostPort& address, bool has_tokens,
                            bool insecure) {
  if (IsLoopbackHost(address.host) || has_tokens || insecure) return "";
  return absl::StrCat(
      field, " '", address.host, ":", address.port,
      "' is reachable from other machines: give --auth-tokens FILE (and --tls-cert/--tls-key), "
      "or --insecure to serve it without authentication");
}

}  // namespace uavrecon::server
