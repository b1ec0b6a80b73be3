#include "proto/json.h"

#include "absl/strings/str_cat.h"
#include "google/protobuf/util/json_util.h"

namespace uavrecon::proto {

absl::StatusOr<std::string> MessageToJson(const google::protobuf::Message& message, JsonStyle style) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  if (style == JsonStyle::kDocument) {
    options.add_whitespace = true;
    options.always_print_primitive_fields = true;
  }
  std::string json;
  const auto status = google::protobuf::util::MessageToJsonString(message, &json, options);
  if (!status.ok()) {
    return absl::InternalError(absl::StrCat("cannot print ", message.GetTypeName(), " as JSON: ",
                                            status.message().as_string()));
  }
  return json;
}

}  // namespace uavrecon::proto
