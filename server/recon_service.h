// The ReconService of proto/uavrecon/v1/service.proto over the repository, the worker pool and
// the event hub (callback API). Every request is logged in one line; errors are the
// application's words (see service.proto) with messages that name the field and value.
#ifndef UAVRECON_SERVER_RECON_SERVICE_H_
#define UAVRECON_SERVER_RECON_SERVICE_H_

#include <atomic>
#include <cstdint>
#include <filesystem>

#include "server/asset_policy.h"
#include "server/event_hub.h"
#include "server/mission_executor.h"
#include "server/mission_worker_pool.h"
#include "storage/mission_repository.h"
#include "uavrecon/v1/service.grpc.pb.h"

namespace uavrecon::server {

struct ServiceLimits {
  int default_page_size = 50;
  int max_page_size = 1000;
  // All uploads of one CreateMission together.
  int64_t max_upload_bytes = 32 << 20;
  // Events waiting per watcher before metrics samples are coalesced.
  size_t watch_queue_capacity = 256;
};

class ReconServiceImpl final : public uavrecon::v1::ReconService::CallbackService {
 public:
  ReconServiceImpl(storage::MissionRepository* repository, EventHub* hub, MissionWorkerPool* pool,
                   MissionExecutor* executor, const AssetPolicy* assets, ServiceLimits limits)
      : repository_(repository), hub_(hub), pool_(pool), executor_(executor), assets_(assets), limits_(limits) {}

  grpc::ServerUnaryReactor* CreateMission(grpc::CallbackServerContext* context,
                                          const uavrecon::v1::CreateMissionRequest* request,
                                          uavrecon::v1::Mission* response) override;
  grpc::ServerUnaryReactor* GetMission(grpc::CallbackServerContext* context,
                                       const uavrecon::v1::GetMissionRequest* request,
                                       uavrecon::v1::Mission* response) override;
  grpc::ServerUnaryReactor* ListMissions(grpc::CallbackServerContext* context,
                                         const uavrecon::v1::ListMissionsRequest* request,
                                         uavrecon::v1::ListMissionsResponse* response) override;
  grpc::ServerUnaryReactor* CancelMission(grpc::CallbackServerContext* context,
                                          const uavrecon::v1::CancelMissionRequest* request,
                                          uavrecon::v1::Mission* response) override;
  grpc::ServerUnaryReactor* DeleteMission(grpc::CallbackServerContext* context,
                                          const uavrecon::v1::DeleteMissionRequest* request,
                                          uavrecon::v1::DeleteMissionResponse* response) override;
  grpc::ServerWriteReactor<uavrecon::v1::MissionEvent>* WatchMission(
      grpc::CallbackServerContext* context, const uavrecon::v1::WatchMissionRequest* request) override;
  grpc::ServerWriteReactor<uavrecon::v1::FileChunk>* DownloadCloud(
      grpc::CallbackServerContext* context, const uavrecon::v1::DownloadCloudRequest* request) override;
  grpc::ServerWriteReactor<uavrecon::v1::FileChunk>* DownloadArtifact(
      grpc::CallbackServerContext* context, const uavrecon::v1::DownloadArtifactRequest* request) override;
  grpc::ServerUnaryReactor* CompareMissions(grpc::CallbackServerContext* context,
                                            const uavrecon::v1::CompareMissionsRequest* request,
                                            uavrecon::v1::CompareMissionsResponse* response) override;

  // From now on CreateMission is UNAVAILABLE (graceful shutdown).
  void StopAccepting() { accepting_.store(false); }

 private:
  absl::Status DoCreate(const uavrecon::v1::CreateMissionRequest& request, uavrecon::v1::Mission* response);
  absl::Status DoCancel(const uavrecon::v1::CancelMissionRequest& request, uavrecon::v1::Mission* response);
  absl::Status DoCompare(const uavrecon::v1::CompareMissionsRequest& request,
                         uavrecon::v1::CompareMissionsResponse* response);
  grpc::ServerWriteReactor<uavrecon::v1::FileChunk>* Download(const std::string& name, uavrecon::v1::ArtifactKind kind);

  storage::MissionRepository* repository_;
  EventHub* hub_;
  MissionWorkerPool* pool_;
  MissionExecutor* executor_;
  const AssetPolicy* assets_;
  const ServiceLimits limits_;
  std::atomic<bool> accepting_{true};
};

// `missions/{id}` -> id; INVALID_ARGUMENT naming `field` and the value otherwise.
absl::StatusOr<std::string> MissionIdFromName(const std::string& field, const std::string& name);

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_RECON_SERVICE_H_
