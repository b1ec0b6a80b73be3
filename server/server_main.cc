// uavrecon-server: hosts reconstruction missions in worker threads and serves ReconService.
//
//   uavrecon-server [--data-dir DIR] [--grpc-address HOST:PORT] [--http-address HOST:PORT]
//                   [--web-dir DIR] [--workers N] [--mission-threads 1|2] [--queue-capacity N]
//                   [--max-attempts N] [--assets-dir DIR]
//                   [--grace-period-s S]
//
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

int main(int argc, char** argv) {
  using uavrecon::server::ServerLog;
  // Missions give the same bytes on every x86-64 CPU only with glibc's portable math functions
  // (docs/determinism.md). Restarts the process once, before any thread starts, if needed.
  if (absl::Status numerics = uavrecon::numerics::ConfigureProcessNumerics(argv); !numerics.ok()) {
    std::cerr << "uavrecon-server: " << (numerics.code() == absl::StatusCode::kInvalidArgument ? "" : "warning: ")
              << numerics.message() << "\n";
    if (numerics.code() == absl::StatusCode::kInvalidArgument) return 2;
  }
  uavrecon::server::ServerOptions options;
  options.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string data_dir = options.data_dir.string();
  std::string assets_dir;
  double grace_period_s = 30.0;
  std::vector<std::string> imports;
  uavrecon::server::http::HttpOptions http_options;
  std::string web_dir = UAVRECON_DEFAULT_WEB_DIR;

  CLI::App app{"uavrecon-server: autonomous 3D reconstruction missions over gRPC (uavrecon.v1.ReconService)"};
  app.add_option("--data-dir", data_dir, "Folder for the SQLite store and the result files")->capture_default_str();
  app.add_option("--grpc-address", options.grpc_address, "host:port to listen on (port 0: any free port)")
      ->capture_default_str();
  app.add_option("--http-address", http_options.address,
                 "host:port for REST JSON, event streams and the web viewer (port 0: any free port; empty: no HTTP)")
      ->capture_default_str();
  app.add_option("--http-allowed-host", http_options.allowed_hosts,
                 "A name clients reach the HTTP face by, besides the loopback names and the bound address "
                 "(repeatable; '*' for any). Requests with another Host header are refused (DNS rebinding)");
  app.add_option("--web-dir", web_dir, "The viewer's static files, served at /")->capture_default_str();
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
  uavrecon::spec::CostLimits& cost = options.limits.cost;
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
  app.add_option("--queue-capacity", options.queue_capacity, "Missions that may wait to start")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--assets-dir", assets_dir, "Folder whose files (meshes, textures) specs may name; default none");
  app.add_option("--import", imports,
                 "Result folder of `uavrecon run` / `experiment` to load as an ended mission before serving "
                 "(repeatable; the mission id is the folder name; already imported ids are kept)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--grace-period-s", grace_period_s, "On SIGTERM, how long running missions may finish")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  options.data_dir = data_dir;
  options.assets_dir = assets_dir;
  // Fault injection for the crash-safety tests only (tests/server/server_process_test.cc).
  if (const char* crash_point = std::getenv("UAVRECON_TEST_CRASH_POINT"); crash_point != nullptr) {
    options.crash_point = crash_point;
  }

  // Block the stop signals in every thread (the mask is inherited), then wait for them here.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  auto server = uavrecon::server::ReconServer::Start(options);
  if (!server.ok()) {
    std::cerr << "uavrecon-server: " << server.status().message() << "\n";
    return server.status().code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
  }
  for (const std::string& dir : imports) {
    auto imported = uavrecon::server::ImportResultDirectory((*server)->repository(), dir);
    if (imported.ok()) {
      ServerLog(absl::StrCat("imported ", dir, " as ", *imported));
    } else if (imported.status().code() == absl::StatusCode::kAlreadyExists) {
      ServerLog(absl::StrCat("not importing ", dir, ": ", imported.status().message()));
    } else {
      std::cerr << "uavrecon-server: --import " << dir << ": " << imported.status().message() << "\n";
      (*server)->Shutdown(absl::ZeroDuration());
      return 2;
    }
  }
  std::unique_ptr<uavrecon::server::http::HttpGateway> http;
  if (!http_options.address.empty()) {
    http_options.web_dir = web_dir;
    auto started = uavrecon::server::http::HttpGateway::Start(&(*server)->service(), http_options);
    if (!started.ok()) {
      std::cerr << "uavrecon-server: " << started.status().message() << "\n";
      (*server)->Shutdown(absl::ZeroDuration());
      return started.status().code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
    }
    http = std::move(*started);
  }
  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  ServerLog(absl::StrCat("received ", signal_number == SIGTERM ? "SIGTERM" : "SIGINT"));
  // Missions get the grace period while both faces still answer (watchers see them end).
  (*server)->Shutdown(absl::Seconds(grace_period_s));
  if (http != nullptr) http->Stop();
  return 0;
}
