// Errors of the HTTP API: {"code": "NOT_FOUND", "message": "..."} with the HTTP status that
// matches the status code. Messages are printed with proto::MessageToJson (proto/json.h,
// compact style: proto field names, enums as names).
#ifndef UAVRECON_SERVER_HTTP_JSON_H_
#define UAVRECON_SERVER_HTTP_JSON_H_

#include <string>

#include "absl/status/status.h"

namespace uavrecon::server::http {

int HttpStatusFor(absl::StatusCode code);
std::string ErrorJson(const absl::Status& status);

}  // namespace uavrecon::server::http

#endif  // UAVRECON_SERVER_HTTP_JSON_H_
