// The whole service in one object: store, worker pool, gRPC server with health checking and
// reflection. Used by `uavrecon-server` (server_main.cc) and by in-process tests.
#ifndef UAVRECON_SERVER_RECON_SERVER_H_
#define UAVRECON_SERVER_RECON_SERVER_H_

#include <grpcpp/grpcpp.h>

#include <filesystem>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "server/asset_policy.h"
#include "server/auth/tls_files.h"
#include "server/auth/token_table.h"
#include "server/event_hub.h"
#include "server/mission_executor.h"
#include "server/mission_worker_pool.h"
#include "server/planner_link/planner_link_service.h"
#include "server/recon_service.h"
#include "storage/mission_repository.h"

namespace uavrecon::server {

struct ServerOptions {
  std::filesystem::path data_dir = "./uavrecon-data";
  // host:port; port 0 picks a free one (see ReconServer::port()).
  std::string grpc_address = "127.0.0.1:50051";
  int workers = 2;
  // Threads per mission (mission::RunOptions::threads): 1, or 2 to pipeline rendering and SLAM.
  int mission_threads = 1;
  int queue_capacity = 64;
  // A mission still unfinished at start-up after this many attempts (each one a run during
  // which the server died) is recorded FAILED instead of run again: a spec that crashes the
  // server must not crash it on every restart.
  int max_attempts = 2;
  // Folder whose files specs may name; empty: none (built-in shapes, textures and uploads only).
  std::filesystem::path assets_dir;
  ServiceLimits limits;
  // Bearer tokens every call must carry (auth/token_table.h); null: none needed, which is
  // refused for a grpc_address other machines can reach unless `insecure`.
  std::shared_ptr<const auth::TokenTable> tokens;
  bool insecure = false;
  // TLS for gRPC; not enabled(): plaintext.
  auth::TlsFiles tls;
  // Test-only: the process exits at once (as if killed) when storage passes this crash point
  // (see MissionRepository::set_crash_point_hook). Empty: never.
  std::string crash_point;
};

// Every problem of `options`, one per line, naming the option and its value: workers >= 1,
// mission_threads 1 or 2, queue_capacity >= 0, max_attempts >= 1, grpc_address HOST:PORT, data_dir
// not empty, assets_dir empty or a folder, tokens unless the address is loopback or `insecure`, TLS
// files that load (auth::ValidateTlsFiles), and the service limits (1 <= default_page_size <=
// max_page_size, max_upload_bytes in 0..1 GiB, watch_queue_capacity >= 1). OK when none.
absl::Status ValidateServerOptions(const ServerOptions& options);

class ReconServer {
 public:
  // Opens the store, re-queues missions a crash left PENDING or RUNNING (they re-run from the
  // start: missions are deterministic), and starts serving. INVALID_ARGUMENT for bad options
  // (ValidateServerOptions),
  // UNAVAILABLE when the address cannot be bound, INTERNAL for a store it cannot open.
  static absl::StatusOr<std::unique_ptr<ReconServer>> Start(const ServerOptions& options);
  ~ReconServer();

  int port() const { return port_; }
  storage::MissionRepository& repository() { return *repository_; }
  // For other faces of the service (server/http).
  MissionService& service() { return *service_; }

  // Graceful stop: refuse new missions, let running ones finish for up to `grace`, cancel
  // the rest (recorded CANCELLED with the reason; queued ones stay PENDING for the next
  // start), then stop the gRPC server.
  void Shutdown(absl::Duration grace);

 private:
  ReconServer() = default;
  // An unfinished mission found at start-up: queued again (true), or recorded FAILED when it
  // has had `max_attempts` attempts already (false).
  absl::StatusOr<bool> Recover(const std::string& mission_id, int max_attempts);

  std::unique_ptr<storage::MissionRepository> repository_;
  std::unique_ptr<AssetPolicy> assets_;
  EventHub hub_;
  LiveClouds live_clouds_;
  // EXTERNAL missions' planner slots (issue 21); outlives the executor and the gRPC server.
  std::unique_ptr<PlannerLinkService> planner_links_;
  std::unique_ptr<MissionExecutor> executor_;
  std::unique_ptr<MissionWorkerPool> pool_;
  std::unique_ptr<MissionService> service_;
  std::unique_ptr<ReconServiceImpl> grpc_service_;
  std::unique_ptr<grpc::Server> grpc_server_;
  int port_ = 0;
  bool stopped_ = false;
};

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_RECON_SERVER_H_
