#include "sim/planner/planner.h"

#include "absl/strings/str_cat.h"
#include "sim/planner/coverage_planner.h"
#include "sim/planner/external_planner.h"
#include "sim/planner/known_model_planner.h"

namespace uavrecon::planner {

absl::StatusOr<std::unique_ptr<Planner>> CreatePlanner(const uavrecon::v1::PlannerSpec& spec,
                                                       const Eigen::Vector3d& start_position_m,
                                                       double start_yaw_rad, double start_time_s,
                                                       const PlannerCamera& camera,
                                                       const KnownModelTour* known_tour,
                                                       ExternalPlannerLink* external_link,
                                                       const ExternalSessionInfo* external_session) {
  switch (spec.strategy()) {
    case uavrecon::v1::HELIX:
    case uavrecon::v1::DOUBLE_HELIX:
    case uavrecon::v1::DENSITY_NBV:
    case uavrecon::v1::DENSITY_NBV_PLUS:
    case uavrecon::v1::COVERAGE_NBV: {
      auto planner = CoveragePlanner::Create(spec, start_position_m, start_yaw_rad, start_time_s, camera);
      if (!planner.ok()) return planner.status();
      return std::unique_ptr<Planner>(std::move(*planner));
    }
    case uavrecon::v1::KNOWN_MODEL_COVERAGE: {
      if (known_tour == nullptr) {
        return absl::InvalidArgumentError(
            "planner.strategy KNOWN_MODEL_COVERAGE needs the tour planned from the object's model (the mission plans it)");
      }
      auto planner = KnownModelPlanner::Create(spec, start_position_m, start_yaw_rad, start_time_s, *known_tour);
      if (!planner.ok()) return planner.status();
      return std::unique_ptr<Planner>(std::move(*planner));
    }
    case uavrecon::v1::EXTERNAL: {
      if (external_link == nullptr || external_session == nullptr) {
        return absl::InvalidArgumentError(
            "planner.strategy EXTERNAL needs a planner link: run it on the server, or with `uavrecon run --planner "
            "external --planner-command CMD`");
      }
      auto planner = ExternalPlanner::Create(spec, start_position_m, start_yaw_rad, start_time_s, *external_session,
                                             external_link);
      if (!planner.ok()) return planner.status();
      return std::unique_ptr<Planner>(std::move(*planner));
    }
    default:
      return absl::InvalidArgumentError(absl::StrCat(
          "planner.strategy must be set, got ", uavrecon::v1::PlannerStrategy_Name(spec.strategy())));
  }
}

}  // namespace uavrecon::planner
