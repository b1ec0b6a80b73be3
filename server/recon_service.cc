#include "server/recon_service.h"

#include "absl/strings/str_cat.h"
#include "server/auth/call_authorization.h"
#include "server/server_log.h"
#include "server/stream_reactors.h"

namespace uavrecon::server {
namespace v1 = ::uavrecon::v1;
namespace {

grpc::Status ToGrpc(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

void LogRequest(absl::string_view method, absl::string_view subject, const absl::Status& status) {
  ServerLog(absl::StrCat(method, " ", subject.empty() ? "-" : subject, " -> ", absl::StatusCodeToString(status.code()),
                         status.ok() ? "" : absl::StrCat(": ", status.message().substr(0, 200))));
}

grpc::ServerUnaryReactor* FinishUnary(grpc::CallbackServerContext* context, absl::string_view method,
                                      absl::string_view subject, const absl::Status& status) {
  LogRequest(method, subject, status);
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(ToGrpc(status));
  return reactor;
}

// Moves the value of `result` into `response` and returns its status.
template <typename T>
absl::Status Take(absl::StatusOr<T> result, T* response) {
  if (!result.ok()) return result.status();
  *response = *std::move(result);
  return absl::OkStatus();
}

}  // namespace

absl::Status ReconServiceImpl::Authorize(const grpc::CallbackServerContext* context,
                                         auth::Access needed) const {
  return auth::AuthorizeCall(tokens_.get(), *context, needed);
}

grpc::ServerUnaryReactor* ReconServiceImpl::CreateMission(grpc::CallbackServerContext* context,
                                                          const v1::CreateMissionRequest* request,
                                                          v1::Mission* response) {
  absl::Status status = Authorize(context, auth::Access::kFull);
  if (status.ok()) status = Take(service_->Create(*request), response);
  return FinishUnary(context, "CreateMission",
                     status.ok() ? response->name() : request->mission_id(), status);
}

grpc::ServerUnaryReactor* ReconServiceImpl::GetMission(grpc::CallbackServerContext* context,
                                                       const v1::GetMissionRequest* request,
                                                       v1::Mission* response) {
  absl::Status status = Authorize(context, auth::Access::kRead);
  if (status.ok()) status = Take(service_->Get(request->name()), response);
  return FinishUnary(context, "GetMission", request->name(), status);
}

grpc::ServerUnaryReactor* ReconServiceImpl::ListMissions(grpc::CallbackServerContext* context,
                                                         const v1::ListMissionsRequest* request,
                                                         v1::ListMissionsResponse* response) {
  absl::Status status = Authorize(context, auth::Access::kRead);
  if (status.ok()) status = Take(service_->List(*request), response);
  return FinishUnary(context, "ListMissions", request->filter(), status);
}

grpc::ServerUnaryReactor* ReconServiceImpl::CancelMission(grpc::CallbackServerContext* context,
                                                          const v1::CancelMissionRequest* request,
                                                          v1::Mission* response) {
  absl::Status status = Authorize(context, auth::Access::kFull);
  if (status.ok()) status = Take(service_->Cancel(request->name()), response);
  return FinishUnary(context, "CancelMission", request->name(), status);
}

grpc::ServerUnaryReactor* ReconServiceImpl::DeleteMission(grpc::CallbackServerContext* context,
                                                          const v1::DeleteMissionRequest* request,
                                                          v1::DeleteMissionResponse*) {
  absl::Status status = Authorize(context, auth::Access::kFull);
  if (status.ok()) status = service_->Delete(request->name());
  return FinishUnary(context, "DeleteMission", request->name(), status);
}

grpc::ServerWriteReactor<v1::MissionEvent>* ReconServiceImpl::WatchMission(
    grpc::CallbackServerContext* context, const v1::WatchMissionRequest* request) {
  const absl::Status allowed = Authorize(context, auth::Access::kRead);
  absl::StatusOr<std::string> id =
      allowed.ok() ? service_->CheckWatch(request->name(), request->after_sequence()) : allowed;
  LogRequest("WatchMission", request->name(), id.status());
  if (!id.ok()) return new RefusedStream<v1::MissionEvent>(ToGrpc(id.status()));
  return new WatchReactor(service_->repository(), service_->hub(), *id, request->after_sequence(),
                          service_->limits().watch_queue_capacity);
}

grpc::ServerWriteReactor<v1::FileChunk>* ReconServiceImpl::Download(
    const grpc::CallbackServerContext* context, const std::string& name, v1::ArtifactKind kind) {
  const absl::Status allowed = Authorize(context, auth::Access::kRead);
  absl::StatusOr<storage::ArtifactRecord> artifact =
      allowed.ok() ? service_->Artifact(name, kind) : allowed;
  LogRequest(absl::StrCat("Download ", v1::ArtifactKind_Name(kind)), name, artifact.status());
  if (!artifact.ok()) return new RefusedStream<v1::FileChunk>(ToGrpc(artifact.status()));
  return new FileReactor(*artifact);
}

grpc::ServerWriteReactor<v1::FileChunk>* ReconServiceImpl::DownloadCloud(
    grpc::CallbackServerContext* context, const v1::DownloadCloudRequest* request) {
  return Download(context, request->name(), v1::CLOUD_PLY);
}

grpc::ServerWriteReactor<v1::FileChunk>* ReconServiceImpl::DownloadArtifact(
    grpc::CallbackServerContext* context, const v1::DownloadArtifactRequest* request) {
  return Download(context, request->name(), request->kind());
}

grpc::ServerUnaryReactor* ReconServiceImpl::CompareMissions(
    grpc::CallbackServerContext* context, const v1::CompareMissionsRequest* request,
    v1::CompareMissionsResponse* response) {
  absl::Status status = Authorize(context, auth::Access::kRead);
  if (status.ok()) status = Take(service_->Compare(*request), response);
  return FinishUnary(context, "CompareMissions",
                     absl::StrCat(request->name(), " vs ", request->reference_name()), status);
}

grpc::ServerUnaryReactor* ReconServiceImpl::ImportMission(grpc::CallbackServerContext* context,
                                                          const v1::ImportMissionRequest* request,
                                                          v1::Mission* response) {
  absl::Status status = Authorize(context, auth::Access::kFull);
  if (status.ok()) status = Take(service_->Import(*request), response);
  return FinishUnary(context, "ImportMission", request->mission_id(), status);
}

}  // namespace uavrecon::server
