#include "server/recon_server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "server/host_port.h"
#include "server/server_log.h"

namespace uavrecon::server {
namespace v1 = ::uavrecon::v1;

namespace {

// PlannerLink on the server: the server's tokens, and an attach to a queued or starting
// EXTERNAL mission waits for its slot.
std::unique_ptr<PlannerLinkService> MakePlannerLinks(storage::MissionRepository* repository,
                                                     std::shared_ptr<const auth::TokenTable> tokens) {
  auto check_waiting = [repository](const std::string& mission_id) -> absl::Status {
    absl::StatusOr<v1::Mission> mission = repository->GetMission(mission_id);
    if (!mission.ok()) return mission.status();
    if (mission->spec().planner().strategy() != v1::EXTERNAL) {
      return absl::FailedPreconditionError(absl::StrCat("mission ", mission_id, "'s planner.strategy is ",
                                                        v1::PlannerStrategy_Name(mission->spec().planner().strategy()),
                                                        ", not EXTERNAL"));
    }
    if (mission->state() != v1::Mission::PENDING && mission->state() != v1::Mission::RUNNING) {
      return absl::FailedPreconditionError(
          absl::StrCat("mission ", mission_id, " has ended (", v1::Mission::State_Name(mission->state()), ")"));
    }
    return absl::OkStatus();
  };
  return std::make_unique<PlannerLinkService>(std::move(tokens), std::move(check_waiting));
}

constexpr int64_t kMaxUploadBytesLimit = int64_t{1} << 30;  // gRPC's message size is an int

// TLS with the certificate and key of `tls` when enabled, else plaintext.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> CredentialsFor(const auth::TlsFiles& tls) {
  if (!tls.enabled()) return grpc::InsecureServerCredentials();
  absl::StatusOr<auth::TlsPem> pem = auth::ReadTlsPem(tls);
  if (!pem.ok()) return pem.status();
  grpc::SslServerCredentialsOptions ssl;
  ssl.pem_key_cert_pairs.push_back({pem->private_key, pem->certificate_chain});
  return grpc::SslServerCredentials(ssl);
}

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
  if (options.max_attempts < 1) problems.push_back(absl::StrCat("max_attempts must be >= 1, got ", options.max_attempts));
  if (absl::StatusOr<HostPort> address = ParseHostPort("grpc_address", options.grpc_address); !address.ok()) {
    problems.push_back(std::string(address.status().message()));
  } else if (std::string exposed = ExposureProblem("grpc_address", *address,
                                                   options.tokens != nullptr, options.insecure);
             !exposed.empty()) {
    problems.push_back(exposed);
  }
  if (absl::Status tls = auth::ValidateTlsFiles(options.tls); !tls.ok())
    problems.push_back(std::string(tls.message()));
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
  const std::pair<const char*, double> cost_limits[] = {
      {"max_ground_truth_samples", limits.cost.max_ground_truth_samples},
      {"max_camera_frames", limits.cost.max_camera_frames},
      {"max_rays_per_frame", limits.cost.max_rays_per_frame},
      {"max_physics_steps", limits.cost.max_physics_steps}};
  for (const auto& [name, value] : cost_limits) {
    if (!(value > 0) || !std::isfinite(value)) {
      problems.push_back(absl::StrCat("limits.cost.", name, " must be a finite number > 0, got ", value));
    }
  }
  if (problems.empty()) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrJoin(problems, "\n"));
}

absl::StatusOr<std::unique_ptr<ReconServer>> ReconServer::Start(const ServerOptions& options) {
  if (absl::Status valid = ValidateServerOptions(options); !valid.ok()) return valid;
  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials = CredentialsFor(options.tls);
  if (!credentials.ok()) return credentials.status();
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
                                                        &server->live_clouds_, options.mission_threads,
                                                        options.limits.cost);
  server->planner_links_ = MakePlannerLinks(server->repository_.get(), options.tokens);
  server->executor_->set_planner_links(server->planner_links_.get());
  MissionExecutor* executor = server->executor_.get();
  absl::StatusOr<std::unique_ptr<MissionWorkerPool>> pool = MissionWorkerPool::Create(
      options.workers, options.queue_capacity,
      [executor](const std::string& id, const mission::CancelToken& cancel) { executor->Run(id, cancel); });
  if (!pool.ok()) return pool.status();
  server->pool_ = *std::move(pool);
  server->service_ = std::make_unique<MissionService>(
      server->repository_.get(), &server->hub_, server->pool_.get(), executor,
      server->assets_.get(), &server->live_clouds_, options.limits);
  server->grpc_service_ =
      std::make_unique<ReconServiceImpl>(server->service_.get(), options.tokens);

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.grpc_address, *credentials, &server->port_);
  builder.RegisterService(server->grpc_service_.get());
  builder.RegisterService(server->planner_links_.get());
  // gRPC sets SO_REUSEPORT by default, so a second server on a taken port would start and
  // split the traffic with the first; refuse the port instead.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  // Uploads may be up to the limit plus the spec.
  builder.SetMaxReceiveMessageSize(static_cast<int>(options.limits.max_upload_bytes + (1 << 20)));
  server->grpc_server_ = builder.BuildAndStart();
  if (server->grpc_server_ == nullptr || server->port_ == 0) {
    server->pool_->Shutdown(absl::ZeroDuration());
    return absl::UnavailableError(absl::StrCat("cannot listen on ", options.grpc_address));
  }

  absl::StatusOr<std::vector<std::string>> unfinished = server->repository_->RecoverUnfinishedMissions();
  if (!unfinished.ok()) return unfinished.status();
  int requeued = 0;
  for (const std::string& id : *unfinished) {
    absl::StatusOr<bool> queued = server->Recover(id, options.max_attempts);
    if (!queued.ok()) {
      ServerLog(absl::StrCat("mission ", id, ": cannot recover: ", queued.status().message()));
    } else if (*queued) {
      ++requeued;
    }
  }
  ServerLog(absl::StrCat(
      "uavrecon-server listening on ",
      options.grpc_address.substr(0, options.grpc_address.rfind(':')), ":", server->port_,
      ", data in ", server->repository_->data_dir().string(), ", ", options.workers, " workers, ",
      requeued, " unfinished missions queued again, ", options.tls.enabled() ? "TLS" : "plaintext",
      ", ",
      options.tokens == nullptr ? "no authentication"
                                : absl::StrCat(options.tokens->size(), " bearer tokens")));
  return server;
}

absl::StatusOr<bool> ReconServer::Recover(const std::string& mission_id, int max_attempts) {
  absl::StatusOr<v1::Mission> mission = repository_->GetMission(mission_id);
  if (!mission.ok()) return mission.status();
  // Every attempt of an unfinished mission is one the server died in: an attempt that ends
  // (or a graceful shutdown) ends the mission.
  if (mission->attempt_count() >= max_attempts) {
    const std::string attempts = mission->attempt_count() == 1
                                     ? "this mission's only attempt"
                                     : absl::StrCat("each of this mission's ", mission->attempt_count(), " attempts");
    const std::string reason =
        absl::StrCat("the server stopped during ", attempts, "; it is not run again (--max-attempts ", max_attempts, ")");
    if (absl::Status s = executor_->EndWithoutRunning(mission_id, v1::Mission::FAILED, reason, v1::INTERNAL_ERROR);
        !s.ok()) {
      return s;
    }
    return false;
  }
  if (absl::Status s = pool_->Enqueue(mission_id, /*ignore_capacity=*/true); !s.ok()) return s;
  return true;
}

void ReconServer::Shutdown(absl::Duration grace) {
  if (stopped_) return;
  stopped_ = true;
  // Start can fail half way (a data folder that is a file, a port in use): then only the
  // parts made so far exist, and the destructor comes here with the rest null.
  if (pool_ == nullptr) return;
  ServerLog(absl::StrCat("shutting down: ", pool_->running(), " running missions get ", absl::FormatDuration(grace),
                         " to finish"));
  if (service_ != nullptr) service_->StopAccepting();
  if (executor_ != nullptr) executor_->set_shutting_down();
  pool_->Shutdown(grace);
  if (grpc_server_ != nullptr) {
    grpc_server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
    grpc_server_->Wait();
  }
  ServerLog("stopped");
}

ReconServer::~ReconServer() { Shutdown(absl::ZeroDuration()); }

}  // namespace uavrecon::server
