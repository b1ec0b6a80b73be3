// Spec JSON as a client sends it (CLI file, gRPC spec printed by a client, HTTP POST body):
// parsing and validation must answer every input with a status, never crash, recurse without
// bound or take time beyond the input's size (issue 22).
#include <cstddef>
#include <cstdint>
#include <string>

#include "sim/spec/json.h"
#include "sim/spec/validate.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  absl::StatusOr<uavrecon::v1::MissionSpec> spec = uavrecon::spec::MissionSpecFromJson(text);
  if (spec.ok()) {
    uavrecon::spec::ValidationOptions options;
    options.check_files = false;  // no file system in a fuzz run
    (void)uavrecon::spec::ValidateMissionSpec(*spec, options);
    (void)uavrecon::spec::MissionSpecToJson(*spec);
  }
  return 0;
}
