#include "server/recon_server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>

#include <cstdlib>

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "server/host_port.h"
#include "server/server_log.h"

namespace uavrecon::server {

namespace {

constexpr int64_t kMaxUploadBytesLimit = int64_t{1} << 30;  // gRPC's message size is an int

}  // namespace

absl::Status ValidateServerOptions(const ServerOptions& options) {
  std::vector<std::string> problems;
  if (options.workers < 1) problems.push_back(absl::StrCat("workers must be >= 1, got ", options.workers));
  if (options.mission_threads != 1 && options.mission_threads != 2) {
    problems.push_back(absl::StrCat("mission_threads must be 1 or 2, got ", options.mission_threads));
  }
  if (options.queue_capacity < 0) {
    problems.push_back(absl::StrCat("queue_capacity must be >= 0, got ", options.queue_capacity));
  }
  if (absl::StatusOr<HostPort> address = ParseHostPort("grpc_address", options.grpc_address); !address.ok()) {
    problems.push_back(std::string(address.status().message()));
  }
  if (options.data_dir.empty()) problems.push_back("data_dir must not be empty");
  if (!options.assets_dir.empty() && !std::filesystem::is_directory(options.assets_dir)) {
    problems.push_back(absl::StrCat("assets_dir '", options.assets_dir.string(), "' is not a folder"));
  }
  const ServiceLimits& limits = options.limits;
  if (limits.max_page_size < 1) problems.push_back(absl::StrCat("limits.max_page_size must be >= 1, got ", limits.max_page_size));
  if (limits.default_page_size < 1 || limits.default_page_size > limits.max_page_size) {
    problems.push_back(absl::StrCat("limits.default_page_size must be in [1, max_page_size = ", limits.max_page_size,
                                    "], got ", limits.default_page_size));
  }
  if (limits.max_upload_bytes < 0 || limits.max_upload_bytes > kMaxUploadBytesLimit) {
    problems.push_back(absl::StrCat("limits.max_upload_bytes must be in [0, ", kMaxUploadBytesLimit, "], got ",
                                    limits.max_upload_bytes));
  }
  if (limits.watch_queue_capacity < 1) problems.push_back("limits.watch_queue_capacity must be >= 1, got 0");
  if (problems.empty()) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrJoin(problems, "\n"));
}

absl::StatusOr<std::unique_ptr<ReconServer>> ReconServer::Start(const ServerOptions& options) {
  if (absl::Status valid = ValidateServerOptions(options); !valid.ok()) return valid;
  std::unique_ptr<ReconServer> server(new ReconServer());
  absl::StatusOr<std::unique_ptr<storage::MissionRepository>> repository = storage::MissionRepository::Open(options.data_dir);
  if (!repository.ok()) return repository.status();
  server->repository_ = std::move(*repository);
  if (!options.crash_point.empty()) {
    server->repository_->set_crash_point_hook([point = options.crash_point](absl::string_view passed) {
      if (passed != point) return;
      ServerLog(absl::StrCat("crash point ", passed, " reached: exiting without cleanup"));
      std::_Exit(137);
    });
  }
  server->assets_ = std::make_unique<AssetPolicy>(options.assets_dir);
  server->executor_ = std::make_unique<MissionExecutor>(server->repository_.get(), &server->hub_, server->assets_.get(),
                                                        &server->live_clouds_, options.mission_threads);
  MissionExecutor* executor = server->executor_.get();
  absl::StatusOr<std::unique_ptr<MissionWorkerPool>> pool = MissionWorkerPool::Create(
      options.workers, options.queue_capacity,
      [executor](const std::string& id, const mission::CancelToken& cancel) { executor->Run(id, cancel); });
  if (!pool.ok()) return pool.status();
  server->pool_ = *std::move(pool);
  server->service_ = std::make_unique<MissionService>(server->repository_.get(), &server->hub_, server->pool_.get(),
                                                      executor, server->assets_.get(), &server->live_clouds_,
                                                      options.limits);
  server->grpc_service_ = std::make_unique<ReconServiceImpl>(server->service_.get());

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.grpc_address, grpc::InsecureServerCredentials(), &server->port_);
  builder.RegisterService(server->grpc_service_.get());
  // Uploads may be up to the limit plus the spec.
  builder.SetMaxReceiveMessageSize(static_cast<int>(options.limits.max_upload_bytes + (1 << 20)));
  server->grpc_server_ = builder.BuildAndStart();
  if (server->grpc_server_ == nullptr || server->port_ == 0) {
    server->pool_->Shutdown(absl::ZeroDuration());
    return absl::UnavailableError(absl::StrCat("cannot listen on ", options.grpc_address));
  }

  absl::StatusOr<std::vector<std::string>> unfinished = server->repository_->RecoverUnfinishedMissions();
  if (!unfinished.ok()) return unfinished.status();
  for (const std::string& id : *unfinished) {
    (void)server->pool_->Enqueue(id, /*ignore_capacity=*/true);
  }
  ServerLog(absl::StrCat("uavrecon-server listening on ", options.grpc_address.substr(0, options.grpc_address.rfind(':')),
                         ":", server->port_, ", data in ", server->repository_->data_dir().string(), ", ",
                         options.workers, " workers, ", unfinished->size(), " unfinished missions queued again"));
  return server;
}

void ReconServer::Shutdown(absl::Duration grace) {
  if (stopped_) return;
  stopped_ = true;
  ServerLog(absl::StrCat("shutting down: ", pool_->running(), " running missions get ", absl::FormatDuration(grace),
                         " to finish"));
  service_->StopAccepting();
  executor_->set_shutting_down();
  pool_->Shutdown(grace);
  grpc_server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  grpc_server_->Wait();
  ServerLog("stopped");
}

ReconServer::~ReconServer() { Shutdown(absl::ZeroDuration()); }

}  // namespace uavrecon::server
