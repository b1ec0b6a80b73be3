// One-line log records on stderr, each prefixed with a UTC timestamp. Thread-safe.
#ifndef UAVRECON_SERVER_SERVER_LOG_H_
#define UAVRECON_SERVER_SERVER_LOG_H_

#include "absl/strings/string_view.h"

namespace uavrecon::server {

void ServerLog(absl::string_view line);

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_SERVER_LOG_H_
