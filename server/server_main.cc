// uavrecon-server: hosts reconstruction missions in worker threads and serves ReconService.
//
//   uavrecon-server [--data-dir DIR] [--grpc-address HOST:PORT] [--http-address HOST:PORT]
//                   [--web-dir DIR] [--workers N] [--mission-threads 1|2] [--queue-capacity N]
//                   [--max-attempts N] [--assets-dir DIR]
//                   [--auth-tokens FILE] [--tls-cert PEM --tls-key PEM] [--insecure]
//                   [--grace-period-s S]
//
// A listener on an address other machines can reach needs --auth-tokens (or an explicit
// --insecure); docs/service.md, "Security".
// SIGTERM / SIGINT: stop accepting missions, let running ones finish for the grace period,
// cancel the rest, exit 0. After a crash the next start re-runs unfinished missions.
#include <pthread.h>
#include <signal.h>

#include <cstdlib>
#include <iostream>
#include <thread>
#include <tuple>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/strings/str_cat.h"
#include "server/http/http_gateway.h"
#include "server/recon_server.h"
#include "server/result_import.h"
#include "server/server_log.h"
#include "sim/numerics/numerics_mode.h"

namespace {
namespace server = ::uavrecon::server;

// Everything the command line sets, before it becomes the two faces' options.
struct Flags {
  server::ServerOptions options;
  server::http::HttpOptions http;
  std::string data_dir = server::ServerOptions().data_dir.string();
  std::string assets_dir;
  std::string web_dir = UAVRECON_DEFAULT_WEB_DIR;
  std::string auth_tokens_file;
  int http_request_timeout_s = 10;
  double grace_period_s = 30.0;
  std::vector<std::string> imports;
};

void AddServiceFlags(CLI::App& app, Flags& flags) {
  server::ServerOptions& options = flags.options;
  app.add_option("--data-dir", flags.data_dir, "Folder for the SQLite store and the result files")->capture_default_str();
  app.add_option("--grpc-address", options.grpc_address, "host:port to listen on (port 0: any free port)")
      ->capture_default_str();
  app.add_option("--http-address", flags.http.address,
                 "host:port for REST JSON, event streams and the web viewer (port 0: any free port; empty: no HTTP)")
      ->capture_default_str();
  app.add_option("--web-dir", flags.web_dir, "The viewer's static files, served at /")->capture_default_str();
  app.add_option("--mission-threads", options.mission_threads,
                 "Threads per mission: 1, or 2 to render the next frame while SLAM tracks this one")
      ->check(CLI::Range(1, 2))
      ->capture_default_str();
  app.add_option("--workers", options.workers, "Missions run at once (default: cores)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--max-attempts", options.max_attempts,
                 "A mission the server died running this many times is recorded FAILED at the next start "
                 "instead of run again")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--queue-capacity", options.queue_capacity, "Missions that may wait to start")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--assets-dir", flags.assets_dir, "Folder whose files (meshes, textures) specs may name; default none");
  app.add_option("--import", flags.imports,
                 "Result folder of `uavrecon run` / `experiment` to load as an ended mission before serving "
                 "(repeatable; the mission id is the folder name; already imported ids are kept)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--grace-period-s", flags.grace_period_s, "On SIGTERM, how long running missions may finish")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
}

void AddCostFlags(CLI::App& app, uavrecon::spec::CostLimits& cost) {
  const std::tuple<const char*, double*, const char*> cost_flags[] = {
      {"--max-ground-truth-samples", &cost.max_ground_truth_samples, "object area x eval.ground_truth_density_per_m2"},
      {"--max-camera-frames", &cost.max_camera_frames, "limits.max_sim_time_s x camera.frame_rate_hz"},
      {"--max-rays-per-frame", &cost.max_rays_per_frame, "rays of one stereo frame (2 x width x height x edge samples)"},
      {"--max-physics-steps", &cost.max_physics_steps, "limits.max_sim_time_s x vehicle.physics_rate_hz"}};
  for (const auto& [flag, limit, what] : cost_flags) {
    app.add_option(flag, *limit, std::string("Refuse specs whose ") + what + " exceeds this (sim/spec/cost.h)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
  }
}

// Tokens, TLS, and what the HTTP face allows a client (docs/service.md, "Security").
void AddSecurityFlags(CLI::App& app, Flags& flags) {
  app.add_option("--auth-tokens", flags.auth_tokens_file,
                 "File of bearer tokens, one 'TOKEN ROLE' per line (ROLE read or full, # comments); every gRPC "
                 "call and HTTP API request must then carry one")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-cert", flags.options.tls.certificate_chain, "PEM certificate chain: serve gRPC and HTTPS over TLS")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-key", flags.options.tls.private_key, "PEM private key of --tls-cert")->check(CLI::ExistingFile);
  app.add_flag("--insecure", flags.options.insecure,
               "Allow a non-loopback address without --auth-tokens (anyone who reaches the port may do anything)");
  app.add_option("--http-allowed-host", flags.http.allowed_hosts,
                 "A name clients reach the HTTP face by, besides the loopback names and the bound address "
                 "(repeatable; '*' for any). Requests with another Host header are refused (DNS rebinding)");
  app.add_option("--http-max-connections-per-client", flags.http.connections.max_connections_per_client,
                 "Open HTTP connections one client address may hold; past it, 429")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--http-request-timeout-s", flags.http_request_timeout_s,
                 "An HTTP request's line, headers and body must arrive within this many seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

// Completes both faces' options from the flags; false (with the reason on stderr) when the
// tokens file cannot be used.
bool FinishOptions(Flags& flags) {
  server::ServerOptions& options = flags.options;
  options.data_dir = flags.data_dir;
  options.assets_dir = flags.assets_dir;
  if (!flags.auth_tokens_file.empty()) {
    auto tokens = server::auth::TokenTable::Load(flags.auth_tokens_file);
    if (!tokens.ok()) {
      std::cerr << "uavrecon-server: --auth-tokens: " << tokens.status().message() << "\n";
      return false;
    }
    options.tokens = std::make_shared<const server::auth::TokenTable>(*std::move(tokens));
  }
  flags.http.web_dir = flags.web_dir;
  flags.http.tokens = options.tokens;
  flags.http.insecure = options.insecure;
  flags.http.tls = options.tls;
  flags.http.connections.request_read_deadline = std::chrono::seconds(flags.http_request_timeout_s);
  // Fault injection for the crash-safety tests only (tests/server/server_process_test.cc).
  if (const char* crash_point = std::getenv("UAVRECON_TEST_CRASH_POINT"); crash_point != nullptr) {
    options.crash_point = crash_point;
  }
  return true;
}

// Loads each --import folder; false after a folder that cannot be imported (already imported
// ids are kept and logged).
bool ImportFolders(server::ReconServer& recon, const std::vector<std::string>& imports) {
  for (const std::string& dir : imports) {
    auto imported = server::ImportResultDirectory(recon.repository(), dir);
    if (imported.ok()) {
      server::ServerLog(absl::StrCat("imported ", dir, " as ", *imported));
    } else if (imported.status().code() == absl::StatusCode::kAlreadyExists) {
      server::ServerLog(absl::StrCat("not importing ", dir, ": ", imported.status().message()));
    } else {
      std::cerr << "uavrecon-server: --import " << dir << ": " << imported.status().message() << "\n";
      return false;
    }
  }
  return true;
}

int ExitCodeFor(const absl::Status& status) { return status.code() == absl::StatusCode::kInvalidArgument ? 2 : 1; }

}  // namespace

int main(int argc, char** argv) {
  // Missions give the same bytes on every x86-64 CPU only with glibc's portable math functions
  // (docs/determinism.md). Restarts the process once, before any thread starts, if needed.
  if (absl::Status numerics = uavrecon::numerics::ConfigureProcessNumerics(argv); !numerics.ok()) {
    std::cerr << "uavrecon-server: " << (numerics.code() == absl::StatusCode::kInvalidArgument ? "" : "warning: ")
              << numerics.message() << "\n";
    if (numerics.code() == absl::StatusCode::kInvalidArgument) return 2;
  }
  Flags flags;
  flags.options.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  CLI::App app{"uavrecon-server: autonomous 3D reconstruction missions over gRPC (uavrecon.v1.ReconService)"};
  AddServiceFlags(app, flags);
  AddCostFlags(app, flags.options.limits.cost);
  AddSecurityFlags(app, flags);
  CLI11_PARSE(app, argc, argv);
  if (!FinishOptions(flags)) return 2;

  // Block the stop signals in every thread (the mask is inherited), then wait for them here.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  auto recon = server::ReconServer::Start(flags.options);
  if (!recon.ok()) {
    std::cerr << "uavrecon-server: " << recon.status().message() << "\n";
    return ExitCodeFor(recon.status());
  }
  if (!ImportFolders(**recon, flags.imports)) {
    (*recon)->Shutdown(absl::ZeroDuration());
    return 2;
  }
  std::unique_ptr<server::http::HttpGateway> http;
  if (!flags.http.address.empty()) {
    auto started = server::http::HttpGateway::Start(&(*recon)->service(), flags.http);
    if (!started.ok()) {
      std::cerr << "uavrecon-server: " << started.status().message() << "\n";
      (*recon)->Shutdown(absl::ZeroDuration());
      return ExitCodeFor(started.status());
    }
    http = std::move(*started);
  }
  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  server::ServerLog(absl::StrCat("received ", signal_number == SIGTERM ? "SIGTERM" : "SIGINT"));
  // Missions get the grace period while both faces still answer (watchers see them end).
  (*recon)->Shutdown(absl::Seconds(flags.grace_period_s));
  if (http != nullptr) http->Stop();
  return 0;
}
