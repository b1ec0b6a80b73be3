// The service under load (issue 8), in process over loopback gRPC, while one mission runs on
// the server's only worker (so the server is as busy as it is in use):
//   BM_GetMissionFrom8Threads  8 client threads x 250 GetMission calls per iteration; reports
//                              calls per second and the p50 / p99 latency over all calls.
//   BM_200WatchStreams         200 WatchMission streams opened at once on the running mission;
//                              each must replay the history and then receive a live event
//                              (one stored after the streams opened).
//                              Reports streams that did so and streams that failed.
// Machines here are shared: read the medians over repetitions (`make bench`).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>

#include "server/recon_server.h"
#include "sim/spec/defaults.h"

namespace uavrecon::server {
namespace {
namespace v1 = ::uavrecon::v1;

struct LoadedServer {
  std::unique_ptr<ReconServer> server;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::ReconService::Stub> stub;
  std::string mission = "missions/busy";

  LoadedServer() {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "uavrecon_server_bench";
    std::filesystem::remove_all(dir);
    ServerOptions options;
    options.data_dir = dir;
    options.grpc_address = "127.0.0.1:0";
    options.workers = 1;
    server = std::move(*ReconServer::Start(options));
    channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(server->port()), grpc::InsecureChannelCredentials());
    stub = v1::ReconService::NewStub(channel);
    v1::CreateMissionRequest request;
    v1::MissionSpec spec = spec::DefaultMissionSpec();
    spec.mutable_camera()->set_width_px(320);
    spec.mutable_camera()->set_height_px(240);
    spec.mutable_planner()->set_strategy(v1::HELIX);
    *request.mutable_mission()->mutable_spec() = spec;
    request.set_mission_id("busy");
    v1::Mission created;
    grpc::ClientContext context;
    (void)stub->CreateMission(&context, request, &created);
  }
  ~LoadedServer() {
    v1::CancelMissionRequest cancel;
    cancel.set_name(mission);
    v1::Mission ignored;
    grpc::ClientContext context;
    (void)stub->CancelMission(&context, cancel, &ignored);
    server->Shutdown(absl::Seconds(10));
  }
};

LoadedServer& Server() {
  static LoadedServer* server = new LoadedServer();
  return *server;
}

void BM_GetMissionFrom8Threads(benchmark::State& state) {
  LoadedServer& loaded = Server();
  constexpr int kThreads = 8, kCallsPerThread = 250;
  std::vector<double> latencies_us;
  int64_t errors = 0;
  for (auto _ : state) {
    std::vector<std::vector<double>> per_thread(kThreads);
    std::atomic<int64_t> failed{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        v1::GetMissionRequest request;
        request.set_name(loaded.mission);
        for (int i = 0; i < kCallsPerThread; ++i) {
          grpc::ClientContext context;
          context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
          v1::Mission mission;
          const auto start = std::chrono::steady_clock::now();
          if (!loaded.stub->GetMission(&context, request, &mission).ok()) ++failed;
          per_thread[static_cast<size_t>(t)].push_back(
              std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
        }
      });
    }
    for (auto& thread : threads) thread.join();
    for (const auto& v : per_thread) latencies_us.insert(latencies_us.end(), v.begin(), v.end());
    errors += failed.load();
  }
  std::sort(latencies_us.begin(), latencies_us.end());
  auto percentile = [&](double p) { return latencies_us[static_cast<size_t>(p * (latencies_us.size() - 1))]; };
  state.counters["calls_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kThreads * kCallsPerThread, benchmark::Counter::kIsRate);
  state.counters["p50_us"] = percentile(0.50);
  state.counters["p99_us"] = percentile(0.99);
  state.counters["errors"] = static_cast<double>(errors);
}
BENCHMARK(BM_GetMissionFrom8Threads)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(4);

void BM_200WatchStreams(benchmark::State& state) {
  LoadedServer& loaded = Server();
  constexpr int kStreams = 200;
  int64_t held = 0, failed = 0;
  for (auto _ : state) {
    std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
    std::vector<std::unique_ptr<grpc::ClientReader<v1::MissionEvent>>> readers;
    for (int i = 0; i < kStreams; ++i) {
      contexts.push_back(std::make_unique<grpc::ClientContext>());
      contexts.back()->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
      v1::WatchMissionRequest request;
      request.set_name(loaded.mission);
      readers.push_back(loaded.stub->WatchMission(contexts.back().get(), request));
    }
    // Every stream reads until it has the history and one event stored after it opened.
    auto history = loaded.server->repository().ListEvents("busy", 0, 1 << 30);
    const int64_t last_stored = history.ok() && !history->empty() ? history->back().sequence() : 0;
    std::vector<std::thread> threads;
    std::atomic<int64_t> ok{0}, bad{0};
    for (int t = 0; t < 8; ++t) {
      threads.emplace_back([&, t] {
        for (int i = t; i < kStreams; i += 8) {
          v1::MissionEvent event;
          bool live = false;
          while (!live && readers[static_cast<size_t>(i)]->Read(&event)) {
            live = event.sequence() > last_stored;
          }
          (live ? ok : bad)++;
        }
      });
    }
    for (auto& thread : threads) thread.join();
    for (auto& context : contexts) context->TryCancel();
    for (auto& reader : readers) (void)reader->Finish();
    held += ok.load();
    failed += bad.load();
  }
  state.counters["streams_held"] = static_cast<double>(held) / static_cast<double>(state.iterations());
  state.counters["streams_failed"] = static_cast<double>(failed) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_200WatchStreams)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace
}  // namespace uavrecon::server

// main: bench/bench_main.cc (portable libm first, then the benchmarks).
