#include "tests/server/server_test_support.h"

#include <gtest/gtest.h>

#include <thread>

#include "absl/strings/str_cat.h"
#include "sim/spec/defaults.h"

namespace uavrecon::server::testing {
namespace v1 = ::uavrecon::v1;

v1::MissionSpec ShortSpec(double sim_time_s) {
  v1::MissionSpec spec = spec::DefaultMissionSpec();
  spec.set_display_name("short test mission");
  spec.mutable_camera()->set_width_px(320);
  spec.mutable_camera()->set_height_px(240);
  spec.mutable_planner()->set_strategy(v1::HELIX);
  spec.mutable_limits()->set_max_sim_time_s(sim_time_s);
  return spec;
}

std::filesystem::path FreshDir(const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / absl::StrCat("srv_", info->test_suite_name(), "_", info->name(), suffix);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

RunningServer StartServer(ServerOptions options) {
  RunningServer running;
  options.grpc_address = "127.0.0.1:0";
  auto server = ReconServer::Start(options);
  EXPECT_TRUE(server.ok()) << server.status();
  if (!server.ok()) return running;
  running.server = std::move(*server);
  running.address = absl::StrCat("127.0.0.1:", running.server->port());
  running.channel = grpc::CreateChannel(running.address, grpc::InsecureChannelCredentials());
  running.stub = v1::ReconService::NewStub(running.channel);
  return running;
}

std::unique_ptr<grpc::ClientContext> Deadline(double seconds) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000)));
  return context;
}

grpc::Status Create(v1::ReconService::Stub& stub, const v1::MissionSpec& spec, v1::Mission* mission,
                    const std::string& mission_id) {
  v1::CreateMissionRequest request;
  *request.mutable_mission()->mutable_spec() = spec;
  request.set_mission_id(mission_id);
  return stub.CreateMission(Deadline().get(), request, mission);
}

v1::Mission WaitForEnd(v1::ReconService::Stub& stub, const std::string& name, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
  v1::Mission mission;
  for (;;) {
    v1::GetMissionRequest request;
    request.set_name(name);
    const grpc::Status status = stub.GetMission(Deadline().get(), request, &mission);
    EXPECT_TRUE(status.ok()) << status.error_message();
    const bool ended = mission.state() == v1::Mission::SUCCEEDED || mission.state() == v1::Mission::FAILED ||
                       mission.state() == v1::Mission::CANCELLED;
    if (!status.ok() || ended || std::chrono::steady_clock::now() > until) return mission;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

std::vector<v1::MissionEvent> WatchAll(v1::ReconService::Stub& stub, const std::string& name, grpc::Status* status,
                                       int64_t after_sequence) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::minutes(10));
  v1::WatchMissionRequest request;
  request.set_name(name);
  request.set_after_sequence(after_sequence);
  auto reader = stub.WatchMission(&context, request);
  std::vector<v1::MissionEvent> events;
  v1::MissionEvent event;
  while (reader->Read(&event)) events.push_back(event);
  *status = reader->Finish();
  return events;
}

Download Fetch(v1::ReconService::Stub& stub, const std::string& name, v1::ArtifactKind kind) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  v1::DownloadArtifactRequest request;
  request.set_name(name);
  request.set_kind(kind);
  auto reader = stub.DownloadArtifact(&context, request);
  Download download;
  v1::FileChunk chunk;
  bool first = true;
  while (reader->Read(&chunk)) {
    if (first) {
      download.total_size_bytes = chunk.total_size_bytes();
      download.sha256 = chunk.sha256();
      first = false;
    }
    EXPECT_LE(chunk.data().size(), 64u * 1024u);
    download.bytes += chunk.data();
  }
  download.status = reader->Finish();
  return download;
}

}  // namespace uavrecon::server::testing
