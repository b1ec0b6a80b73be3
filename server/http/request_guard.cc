#include "server/http/request_guard.h"

#include <algorithm>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"

namespace uavrecon::server::http {
namespace {

// "example.org:8080" -> "example.org", "[::1]:80" -> "[::1]", "localhost" -> "localhost".
std::string HostName(absl::string_view authority) {
  if (absl::StartsWith(authority, "[")) {
    const size_t close = authority.find(']');
    return std::string(close == absl::string_view::npos ? authority : authority.substr(0, close + 1));
  }
  return std::string(authority.substr(0, authority.find(':')));
}

bool IsWildcard(absl::string_view host) { return host.empty() || host == "0.0.0.0" || host == "::" || host == "[::]"; }

bool HostAllowed(absl::string_view host_header, const RequestGuardOptions& options) {
  const std::string host = absl::AsciiStrToLower(HostName(host_header));
  const auto listed = [&](const std::vector<std::string>& names) {
    return std::any_of(names.begin(), names.end(),
                       [&](const std::string& name) { return name == "*" || absl::AsciiStrToLower(name) == host; });
  };
  if (listed({"localhost", "127.0.0.1", "[::1]"})) return true;
  if (listed(options.allowed_hosts)) return true;
  if (!IsWildcard(options.bound_host)) return host == absl::AsciiStrToLower(options.bound_host);
  return options.allowed_hosts.empty();  // a wildcard bind with no names given: any
}

bool ChangesState(absl::string_view method) {
  return method == "POST" || method == "PUT" || method == "PATCH" || method == "DELETE";
}

}  // namespace

std::optional<Refusal> CheckRequest(absl::string_view method, absl::string_view host_header,
                                    absl::string_view origin_header, absl::string_view content_type,
                                    const RequestGuardOptions& options) {
  if (!HostAllowed(host_header, options)) {
    return Refusal{403, absl::StrCat("Host '", host_header,
                                     "' is not a name of this server (uavrecon-server --http-allowed-host adds one)")};
  }
  if (!ChangesState(method)) return std::nullopt;
  if (!origin_header.empty()) {
    absl::string_view authority = origin_header;
    if (!absl::ConsumePrefix(&authority, "http://")) absl::ConsumePrefix(&authority, "https://");
    if (authority == origin_header || absl::AsciiStrToLower(authority) != absl::AsciiStrToLower(host_header)) {
      return Refusal{403, absl::StrCat("cross-site ", method, " from Origin '", origin_header, "' refused")};
    }
  }
  if (method == "POST") {
    const absl::string_view media_type = absl::StripAsciiWhitespace(content_type.substr(0, content_type.find(';')));
    if (!absl::EqualsIgnoreCase(media_type, "application/json")) {
      return Refusal{415, absl::StrCat("POST needs Content-Type: application/json, got '", content_type, "'")};
    }
  }
  return std::nullopt;
}

std::optional<auth::Access> AccessNeeded(absl::string_view method, absl::string_view path) {
  const bool reads = method == "GET" || method == "HEAD";
  if (reads && !absl::StartsWith(path, "/api/")) return std::nullopt;  // /healthz, the viewer
  if (reads || (method == "POST" && path == "/api/v1/compare")) return auth::Access::kRead;
  return auth::Access::kFull;
}

std::string CredentialOf(absl::string_view method, absl::string_view path,
                         absl::string_view authorization_header,
                         absl::string_view access_token_param) {
  if (!authorization_header.empty() || access_token_param.empty())
    return std::string(authorization_header);
  if (method != "GET" || !absl::StartsWith(path, "/api/") || !absl::EndsWith(path, "/events"))
    return "";
  return absl::StrCat("Bearer ", access_token_param);
}

}  // namespace uavrecon::server::http
