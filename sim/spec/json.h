// Mission specs as JSON, in protobuf's JSON mapping of uavrecon.v1.MissionSpec.
//
// Loading starts from DefaultMissionSpec() and overrides only the fields the JSON names, so a
// spec file needs just what it changes. Field names may be the proto names
// (`voxel_resolution_m`) or the JSON camelCase names (`voxelResolutionM`). Unknown fields are
// an error that names each of them with its path. Loading checks syntax and types only; call
// ValidateMissionSpec() (validate.h) for value and cross-field checks.
#ifndef UAVRECON_SIM_SPEC_JSON_H_
#define UAVRECON_SIM_SPEC_JSON_H_

#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::spec {

// Parses `json_text` over the defaults. Returns INVALID_ARGUMENT for empty input, malformed or
// truncated JSON (with the byte offset), a top level that is not an object, unknown fields
// (all of them, with paths), and values of the wrong type (with the field path).
// Never crashes on any input. Thread-safe.
absl::StatusOr<uavrecon::v1::MissionSpec> MissionSpecFromJson(std::string_view json_text);

// Reads a spec file; `path` "-" reads standard input. NOT_FOUND when the file does not exist,
// otherwise as MissionSpecFromJson() with the file name in the message.
absl::StatusOr<uavrecon::v1::MissionSpec> LoadMissionSpecFile(const std::string& path);

// Every field, including those at their zero value, with proto field names and enum names,
// indented (proto/json.h's document style). MissionSpecFromJson(*MissionSpecToJson(s)) equals s
// exactly. INTERNAL when protobuf cannot print `spec`. Thread-safe.
absl::StatusOr<std::string> MissionSpecToJson(const uavrecon::v1::MissionSpec& spec);

}  // namespace uavrecon::spec

#endif  // UAVRECON_SIM_SPEC_JSON_H_
