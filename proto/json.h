// Protobuf messages as JSON, in the two forms the project prints: one place that calls
// protobuf's printer and returns its errors instead of dropping them.
#ifndef UAVRECON_PROTO_JSON_H_
#define UAVRECON_PROTO_JSON_H_

#include <string>

#include "absl/status/statusor.h"
#include "google/protobuf/message.h"

namespace uavrecon::proto {

enum class JsonStyle {
  // One line, proto field names (snake_case), fields at their default left out: the API's
  // JSON (REST replies, Server-Sent Events, `uavrecon ... --json`).
  kCompact,
  // Indented, proto field names, every field printed even at its default: files people read
  // and diff (summary.json, spec.json).
  kDocument,
};

// `message` as JSON in `style`. INTERNAL naming the message type and protobuf's reason when
// protobuf cannot print it (such as an Any whose type is unknown, or a Timestamp out of range);
// nothing of a half-printed message is returned.
absl::StatusOr<std::string> MessageToJson(const google::protobuf::Message& message,
                                          JsonStyle style = JsonStyle::kCompact);

}  // namespace uavrecon::proto

#endif  // UAVRECON_PROTO_JSON_H_
