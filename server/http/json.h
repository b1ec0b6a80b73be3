// JSON of the HTTP API: protobuf's JSON mapping with the proto field names (snake_case),
// enums as names; errors as {"code": "NOT_FOUND", "message": "..."} with the HTTP status that
// matches the status code.
#ifndef UAVRECON_SERVER_HTTP_JSON_H_
#define UAVRECON_SERVER_HTTP_JSON_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "google/protobuf/message.h"

namespace uavrecon::server::http {

// `message` as the API's compact JSON (proto/json.h); INTERNAL when protobuf cannot print it.
absl::StatusOr<std::string> ToJson(const google::protobuf::Message& message);
// INVALID_ARGUMENT naming what does not parse.
absl::Status FromJson(const std::string& text, google::protobuf::Message* message);

int HttpStatusFor(absl::StatusCode code);
std::string ErrorJson(const absl::Status& status);

}  // namespace uavrecon::server::http

#endif  // UAVRECON_SERVER_HTTP_JSON_H_
