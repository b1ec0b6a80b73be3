#include "server/server_log.h"

#include <cstdio>
#include <mutex>
#include <string>

#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace uavrecon::server {

void ServerLog(absl::string_view line) {
  static std::mutex mutex;
  const std::string stamp = absl::FormatTime("%Y-%m-%dT%H:%M:%E3SZ", absl::Now(), absl::UTCTimeZone());
  std::lock_guard lock(mutex);
  std::fprintf(stderr, "%s %.*s\n", stamp.c_str(), static_cast<int>(line.size()), line.data());
  std::fflush(stderr);
}

}  // namespace uavrecon::server
