// Shared by the server tests: a short mission spec, an in-process server on an ephemeral
// port with its own data folder, and small client helpers.
#ifndef UAVRECON_TESTS_SERVER_SERVER_TEST_SUPPORT_H_
#define UAVRECON_TESTS_SERVER_SERVER_TEST_SUPPORT_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "server/recon_server.h"
#include "uavrecon/v1/service.grpc.pb.h"

namespace uavrecon::server::testing {

// A mission of a few sim seconds at 320x240 (the first part of the initial helix), which ends
// SUCCEEDED by the sim-time limit.
uavrecon::v1::MissionSpec ShortSpec(double sim_time_s = 4.0);

// A fresh folder under the test temp dir, named after the running test.
std::filesystem::path FreshDir(const std::string& suffix);

struct RunningServer {
  std::unique_ptr<ReconServer> server;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<uavrecon::v1::ReconService::Stub> stub;
  std::string address;
};

// Starts a server on 127.0.0.1 with an ephemeral port. Fails the test when it cannot.
RunningServer StartServer(ServerOptions options);

// A ClientContext with a deadline `seconds` from now.
std::unique_ptr<grpc::ClientContext> Deadline(double seconds = 10.0);

grpc::Status Create(uavrecon::v1::ReconService::Stub& stub, const uavrecon::v1::MissionSpec& spec,
                    uavrecon::v1::Mission* mission, const std::string& mission_id = "");

// Polls GetMission until the mission has ended or `timeout_s` passed; returns the last state.
uavrecon::v1::Mission WaitForEnd(uavrecon::v1::ReconService::Stub& stub, const std::string& name,
                                 double timeout_s = 300.0);

// All events of a WatchMission stream until it ends; `status` receives its final status.
std::vector<uavrecon::v1::MissionEvent> WatchAll(uavrecon::v1::ReconService::Stub& stub, const std::string& name,
                                                 grpc::Status* status, int64_t after_sequence = 0);

// The concatenated bytes of a download stream, with the first chunk's size and SHA-256.
struct Download {
  grpc::Status status;
  std::string bytes;
  int64_t total_size_bytes = -1;
  std::string sha256;
};
Download Fetch(uavrecon::v1::ReconService::Stub& stub, const std::string& name, uavrecon::v1::ArtifactKind kind);

}  // namespace uavrecon::server::testing

#endif  // UAVRECON_TESTS_SERVER_SERVER_TEST_SUPPORT_H_
