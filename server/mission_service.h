// The service's logic, independent of transport: the gRPC service (recon_service.h) and the
// HTTP gateway (server/http/) both call these methods, so every rule lives here once.
// Errors are the application's words (service.proto): INVALID_ARGUMENT, NOT_FOUND,
// ALREADY_EXISTS, FAILED_PRECONDITION, RESOURCE_EXHAUSTED, UNAVAILABLE (shutting down).
// Thread-safe.
#ifndef UAVRECON_SERVER_MISSION_SERVICE_H_
#define UAVRECON_SERVER_MISSION_SERVICE_H_

#include <atomic>
#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "server/asset_policy.h"
#include "server/event_hub.h"
#include "server/live_clouds.h"
#include "server/mission_executor.h"
#include "server/mission_worker_pool.h"
#include "sim/spec/cost.h"
#include "storage/mission_repository.h"
#include "uavrecon/v1/service.pb.h"

namespace uavrecon::server {

struct ServiceLimits {
  int default_page_size = 50;
  int max_page_size = 1000;
  // All uploads of one CreateMission together.
  int64_t max_upload_bytes = 32 << 20;
  // Events waiting per watcher before metrics samples are coalesced.
  size_t watch_queue_capacity = 256;
  // Specs estimated to cost more are refused at CreateMission (sim/spec/cost.h).
  spec::CostLimits cost;
};

class MissionService {
 public:
  MissionService(storage::MissionRepository* repository, EventHub* hub, MissionWorkerPool* pool,
                 MissionExecutor* executor, const AssetPolicy* assets, LiveClouds* live_clouds, ServiceLimits limits)
      : repository_(repository), hub_(hub), pool_(pool), executor_(executor), assets_(assets),
        live_clouds_(live_clouds), limits_(limits) {}

  // Validates (every problem named), stores PENDING, queues. See docs/service.md.
  absl::StatusOr<uavrecon::v1::Mission> Create(const uavrecon::v1::CreateMissionRequest& request);
  absl::StatusOr<uavrecon::v1::Mission> Get(const std::string& name);
  absl::StatusOr<uavrecon::v1::ListMissionsResponse> List(const uavrecon::v1::ListMissionsRequest& request);
  // A queued mission ends CANCELLED at once; a running one is signalled (returns it RUNNING).
  absl::StatusOr<uavrecon::v1::Mission> Cancel(const std::string& name);
  absl::Status Delete(const std::string& name);
  absl::StatusOr<storage::ArtifactRecord> Artifact(const std::string& name, uavrecon::v1::ArtifactKind kind);
  absl::StatusOr<uavrecon::v1::CompareMissionsResponse> Compare(const uavrecon::v1::CompareMissionsRequest& request);
  // The ImportMission RPC (service.proto): id, labels and spec checked as in Create (the spec's
  // files need not exist here), at most limits().max_upload_bytes of artifacts, each kind once.
  absl::StatusOr<uavrecon::v1::Mission> Import(const uavrecon::v1::ImportMissionRequest& request);
  // The mission id of `name` for a watcher, checking that it exists and after_sequence >= 0.
  absl::StatusOr<std::string> CheckWatch(const std::string& name, int64_t after_sequence);
  // The current map of a running mission (PLY bytes), else the stored cloud (empty before
  // the mission has run).
  absl::StatusOr<std::string> LiveCloud(const std::string& name);

  // From now on Create is UNAVAILABLE (graceful shutdown).
  void StopAccepting() { accepting_.store(false); }

  storage::MissionRepository* repository() const { return repository_; }
  EventHub* hub() const { return hub_; }
  const ServiceLimits& limits() const { return limits_; }

 private:
  storage::MissionRepository* repository_;
  EventHub* hub_;
  MissionWorkerPool* pool_;
  MissionExecutor* executor_;
  const AssetPolicy* assets_;
  LiveClouds* live_clouds_;
  const ServiceLimits limits_;
  std::atomic<bool> accepting_{true};
};

// `missions/{id}` -> id; INVALID_ARGUMENT naming `field` and the value otherwise.
absl::StatusOr<std::string> MissionIdFromName(const std::string& field, const std::string& name);

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_MISSION_SERVICE_H_
