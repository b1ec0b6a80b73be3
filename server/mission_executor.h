// Runs one stored mission on the calling (worker) thread: marks the attempt started, resolves
// its files through the asset policy, runs the simulation, stores every event before
// publishing it to watchers, and ends the mission with its artifacts in one transaction. The
// completion event is published only after the artifacts are stored, so a watcher that sees
// it can download the results at once.
#ifndef UAVRECON_SERVER_MISSION_EXECUTOR_H_
#define UAVRECON_SERVER_MISSION_EXECUTOR_H_

#include <atomic>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "server/asset_policy.h"
#include "server/event_hub.h"
#include "server/live_clouds.h"
#include "server/planner_link/planner_link_service.h"
#include "sim/mission/mission_result.h"
#include "sim/spec/cost.h"
#include "storage/mission_repository.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::server {

class MissionExecutor {
 public:
  // `live_clouds` receives the running mission's map every metrics period. Each mission runs
  // with `mission_threads` threads (mission::RunOptions::threads: 1 or 2).
  MissionExecutor(storage::MissionRepository* repository, EventHub* hub, const AssetPolicy* assets,
                  LiveClouds* live_clouds, int mission_threads = 1, spec::CostLimits cost_limits = {})
      : repository_(repository),
        hub_(hub),
        assets_(assets),
        live_clouds_(live_clouds),
        mission_threads_(mission_threads),
        cost_limits_(cost_limits) {}

  // Runs the mission if it is PENDING (a mission cancelled while queued is skipped). Every
  // outcome, including failures to start, ends recorded in the repository.
  void Run(const std::string& mission_id, const mission::CancelToken& cancel);

  // Ends a PENDING mission without running it (cancelled while queued; or, with FAILED and
  // INTERNAL_ERROR, one that the server died running too often) with a stored completion
  // event, and publishes it. `reason` goes into the summary's message, and into the mission's
  // error when `state` is FAILED.
  absl::Status EndWithoutRunning(const std::string& mission_id, uavrecon::v1::Mission::State state,
                                 absl::string_view reason,
                                 uavrecon::v1::TerminationReason termination = uavrecon::v1::CANCELLED_BY_USER);

  // Missions cancelled from now on are recorded as stopped by the server's shutdown.
  void set_shutting_down() { shutting_down_.store(true); }

  // Where EXTERNAL missions offer their planner slot (not owned; null: such missions fail
  // for want of a planner link).
  void set_planner_links(PlannerLinkService* planner_links) { planner_links_ = planner_links; }

 private:
  storage::MissionRepository* repository_;
  EventHub* hub_;
  const AssetPolicy* assets_;
  LiveClouds* live_clouds_;
  int mission_threads_;
  spec::CostLimits cost_limits_;  // the same the service admitted the mission with
  std::atomic<bool> shutting_down_{false};
  PlannerLinkService* planner_links_ = nullptr;
};

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_MISSION_EXECUTOR_H_
