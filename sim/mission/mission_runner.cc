#include "sim/mission/mission_runner.h"

#include "absl/strings/str_cat.h"
#include "sim/mission/mission_loop.h"
#include "sim/spec/validate.h"
#include "sim/world/mesh_loader.h"

namespace uavrecon::mission {

absl::StatusOr<MissionResult> RunMission(const uavrecon::v1::MissionSpec& spec, const RunOptions& options,
                                         MissionObserver* observer, const CancelToken* cancel) {
  spec::ValidationOptions validation;
  validation.base_dir = options.base_dir;
  validation.inspect_mesh = world::InspectMeshFile;
  if (absl::Status valid = spec::ValidateMissionSpec(spec, validation); !valid.ok()) return valid;
  if (options.threads != 1 && options.threads != 2) {
    return absl::InvalidArgumentError(absl::StrCat("threads must be 1 or 2, got ", options.threads));
  }
  auto loop = internal::MissionLoop::Create(spec, options, observer);
  if (!loop.ok()) return loop.status();
  return (*loop)->Run(cancel);
}

}  // namespace uavrecon::mission
