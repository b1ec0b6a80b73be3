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
  validation.cost_limits = options.cost_limits;
  if (absl::Status valid = spec::ValidateMissionSpec(spec, validation); !valid.ok()) return valid;
  if (options.threads != 1 && options.threads != 2) {
    return absl::InvalidArgumentError(absl::StrCat("threads must be 1 or 2, got ", options.threads));
  }
  auto loop = internal::MissionLoop::Create(spec, options, observer, cancel);
  if (loop.status().code() == absl::StatusCode::kCancelled) {
    MissionResult cancelled;  // nothing flown: an empty result that says why
    cancelled.state = uavrecon::v1::Mission::CANCELLED;
    cancelled.error = std::string(loop.status().message());
    cancelled.summary.set_termination_reason(uavrecon::v1::CANCELLED_BY_USER);
    cancelled.summary.set_message(cancelled.error);
    return cancelled;
  }
  if (!loop.ok()) return loop.status();
  return (*loop)->Run(cancel);
}

uavrecon::v1::PlannerClosing PlannerClosingOf(const absl::StatusOr<MissionResult>& result) {
  uavrecon::v1::PlannerClosing closing;
  if (!result.ok()) {
    closing.set_state(uavrecon::v1::Mission::FAILED);
    closing.set_termination_reason(uavrecon::v1::INTERNAL_ERROR);
    closing.set_error(std::string(result.status().message()));
    return closing;
  }
  closing.set_state(result->state);
  closing.set_termination_reason(result->summary.termination_reason());
  closing.set_error(result->error);
  return closing;
}

}  // namespace uavrecon::mission
