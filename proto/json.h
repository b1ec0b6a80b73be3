// Protobuf messages as JSON, in the two forms the project prints: one place that calls
// protobuf's printer and returns its errors instead of dropping them.
#ifndef UAVRECON_PROTO_JSON_H_
#define UAVRECON_PROTO_JSON_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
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
// protobuf cannot print it (such as a Timestamp past the year 9999);
// nothing of a half-printed message is returned.
absl::StatusOr<std::string> MessageToJson(const google::protobuf::Message& message,
                                          JsonStyle style = JsonStyle::kCompact);

// The deepest nesting of objects and arrays the project's JSON readers accept. Deeper input
// is refused before a parser sees it: parsers, copies and printers of a parsed document
// recurse once per level, so a client that chose the depth would choose the stack's size.
inline constexpr int kMaxJsonDepth = 64;

// INVALID_ARGUMENT naming `what` and the byte offset when `text` nests objects and arrays
// deeper than `max_depth`. Scans without parsing (brackets inside strings, escapes included,
// do not count) in O(size) time and O(1) memory; says nothing else about validity.
absl::Status CheckJsonDepth(absl::string_view text, absl::string_view what, int max_depth = kMaxJsonDepth);

}  // namespace uavrecon::proto

#endif  // UAVRECON_PROTO_JSON_H_
