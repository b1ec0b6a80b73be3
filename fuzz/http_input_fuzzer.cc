// What the HTTP face takes from a client before any route runs or while routing: the Host,
// Origin and Content-Type headers (request_guard.h), the path of a static file
// (viewer_files.h), listener addresses (host_port.h), a JSON body's nesting (proto/json.h)
// and the body as a spec. The input is split at its first three NUL bytes into those parts.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "proto/json.h"
#include "server/host_port.h"
#include "server/http/request_guard.h"
#include "server/http/viewer_files.h"
#include "sim/spec/json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts(4);
  size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const size_t nul = input.find('\0', start);
    if (nul == std::string::npos) break;
    parts[i] = input.substr(start, nul - start);
    start = nul + 1;
  }
  parts[3] = input.substr(std::min(start, input.size()));
  namespace http = uavrecon::server::http;
  for (const char* method : {"GET", "POST", "DELETE"}) {
    (void)http::CheckRequest(method, parts[0], parts[1], parts[2], {"127.0.0.1", {}});
    (void)http::CheckRequest(method, parts[0], parts[1], parts[2], {"0.0.0.0", {parts[0]}});
  }
  (void)http::ResolveViewerFile(std::filesystem::temp_directory_path(), parts[3]);
  (void)uavrecon::server::ParseHostPort("address", parts[0]);
  (void)uavrecon::proto::CheckJsonDepth(parts[3], "body");
  (void)uavrecon::spec::MissionSpecFromJson(parts[3]);
  return 0;
}
