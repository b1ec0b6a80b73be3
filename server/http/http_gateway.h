// The HTTP face of the service (cpp-httplib): REST JSON over the same MissionService as gRPC,
// Server-Sent Events for mission events, and the web viewer's static files at `/`.
//
//   GET    /healthz                                   "ok"
//   GET    /api/v1/missions?page_size=&page_token=&filter=
//   POST   /api/v1/missions?mission_id=&request_id=&label=K=V   body: MissionSpec JSON
//          (fields it names override the defaults, as in spec files)
//   GET    /api/v1/missions/{id}
//   POST   /api/v1/missions/{id}:cancel
//   DELETE /api/v1/missions/{id}
//   GET    /api/v1/missions/{id}/cloud.ply
//   GET    /api/v1/missions/{id}/live_cloud.ply         the running mission's current map
//   GET    /api/v1/missions/{id}/artifacts/{file name}  cloud.ply, trajectory_true.tum, ...
//   GET    /api/v1/missions/{id}/events                 SSE; resumes from Last-Event-ID or ?after=
//   POST   /api/v1/compare?name=missions/A&reference_name=missions/B[&max_correspondence_m=]
// Errors: JSON {"code", "message"} with 400/401/403/404/405/409/413/415/429/500/503. Requests run
// on a bounded pool; at most `max_event_streams` SSE streams at once (503 past the cap), so streams
// never take every thread from the API.
#ifndef UAVRECON_SERVER_HTTP_HTTP_GATEWAY_H_
#define UAVRECON_SERVER_HTTP_HTTP_GATEWAY_H_

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/statusor.h"
#include "server/auth/tls_files.h"
#include "server/auth/token_table.h"
#include "server/http/connection_table.h"
#include "server/mission_service.h"

namespace httplib {
class Server;
}

namespace uavrecon::server::http {

struct HttpOptions {
  // host:port; port 0 picks a free one (see HttpGateway::port()).
  std::string address = "127.0.0.1:8080";
  // The viewer's files, served at `/`; empty: no static files.
  std::filesystem::path web_dir;
  int threads = 16;
  int max_event_streams = 12;  // must leave threads for the API
  // Bodies above this are refused with 413 before they are read (a spec is a few KB).
  int64_t max_body_bytes = 4 << 20;
  // Host names (no port) the Host header may carry besides the loopback names and the bound
  // address; "*" for any (request_guard.h).
  std::vector<std::string> allowed_hosts;
  // Slow and idle clients (guarded_server.h).
  ConnectionLimits connections;
  // Bearer tokens every API request must carry (request_guard.h says which need `full`);
  // null: none, which is refused for an address other machines can reach unless `insecure`.
  std::shared_ptr<const auth::TokenTable> tokens;
  bool insecure = false;
  // HTTPS when enabled(): the same certificate and key as gRPC.
  auth::TlsFiles tls;
};

// Every problem of `options`, one per line: address HOST:PORT, threads >= 2,
// 1 <= max_event_streams < threads (each open event stream holds a thread), max_body_bytes
// >= 1024, web_dir empty or a folder, 1 <= connections.max_connections_per_client < threads
// (one client never holds every thread), connection timeouts >= 100 ms,
// max_requests_per_connection >= 1, tokens unless the address is loopback or `insecure`,
// TLS files that load. OK when none.
absl::Status ValidateHttpOptions(const HttpOptions& options);

class HttpGateway {
 public:
  // INVALID_ARGUMENT for bad options (ValidateHttpOptions), UNAVAILABLE when the address
  // cannot be bound.
  static absl::StatusOr<std::unique_ptr<HttpGateway>> Start(MissionService* service, const HttpOptions& options);
  ~HttpGateway();

  int port() const { return port_; }
  // Stops listening and ends open event streams; idempotent.
  void Stop();

 private:
  HttpGateway() = default;
  void Routes();  // every route below, in the order they must be registered
  void Guards();  // logging, the request guard, error and exception replies
  void MissionRoutes();
  void ArtifactRoutes();
  void EventRoutes();
  void CompareRoutes();
  void ViewerRoutes();

  MissionService* service_ = nullptr;
  HttpOptions options_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  std::atomic<int> event_streams_{0};
  std::atomic<bool> stopping_{false};
  int port_ = 0;
};

}  // namespace uavrecon::server::http

#endif  // UAVRECON_SERVER_HTTP_HTTP_GATEWAY_H_
