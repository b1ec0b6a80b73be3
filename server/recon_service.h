// The gRPC face of the service (proto/uavrecon/v1/service.proto, callback API): each method
// checks the caller's bearer token (metadata `authorization`, when the server has tokens),
// logs one line and delegates to MissionService; streams use the reactors of
// stream_reactors.h. Create, Cancel, Delete and Import need a `full` token, the rest `read`.
#ifndef UAVRECON_SERVER_RECON_SERVICE_H_
#define UAVRECON_SERVER_RECON_SERVICE_H_

#include <memory>

#include "server/auth/token_table.h"
#include "server/mission_service.h"
#include "uavrecon/v1/service.grpc.pb.h"

namespace uavrecon::server {

class ReconServiceImpl final : public uavrecon::v1::ReconService::CallbackService {
 public:
  // `tokens` null: every call is allowed.
  ReconServiceImpl(MissionService* service, std::shared_ptr<const auth::TokenTable> tokens)
      : service_(service), tokens_(std::move(tokens)) {}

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
  // ICP over two stored clouds takes up to about a second; it runs on the calling thread.
  grpc::ServerUnaryReactor* CompareMissions(grpc::CallbackServerContext* context,
                                            const uavrecon::v1::CompareMissionsRequest* request,
                                            uavrecon::v1::CompareMissionsResponse* response) override;
  grpc::ServerUnaryReactor* ImportMission(grpc::CallbackServerContext* context,
                                          const uavrecon::v1::ImportMissionRequest* request,
                                          uavrecon::v1::Mission* response) override;

 private:
  grpc::ServerWriteReactor<uavrecon::v1::FileChunk>* Download(
      const grpc::CallbackServerContext* context, const std::string& name,
      uavrecon::v1::ArtifactKind kind);

  // OK when the call's token grants `needed` (or the server has no tokens).
  absl::Status Authorize(const grpc::CallbackServerContext* context, auth::Access needed) const;

  MissionService* service_;
  std::shared_ptr<const auth::TokenTable> tokens_;
};

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_RECON_SERVICE_H_
