// ReconServer::Start and its recovery at start-up (server/recon_server.h): failing cleanly
// when it cannot start, and no crash loops after the server died running a mission.
#include "server/recon_server.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>

#include "absl/strings/str_cat.h"
#include "storage/mission_repository.h"
#include "tests/server/server_test_support.h"

namespace uavrecon::server {
namespace {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

ServerOptions OptionsIn(const fs::path& data_dir) {
  ServerOptions options;
  options.data_dir = data_dir;
  options.grpc_address = "127.0.0.1:0";
  options.workers = 1;
  return options;
}

// Before: Start returned its error and the half-built server's destructor dereferenced the
// parts never made (the binary exited 139).
TEST(ReconServerTest, StartRefusesADataFolderThatIsAFileWithoutCrashing) {
  const fs::path dir = testing::FreshDir("");
  std::ofstream(dir / "not-a-folder") << "x";
  absl::StatusOr<std::unique_ptr<ReconServer>> server = ReconServer::Start(OptionsIn(dir / "not-a-folder"));
  ASSERT_FALSE(server.ok());
  EXPECT_THAT(std::string(server.status().message()), HasSubstr("not-a-folder"));
}

TEST(ReconServerTest, StartRefusesAPortInUseWithoutCrashing) {
  // A listener without SO_REUSEPORT holds the port, as another program would.
  const int holder = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(holder, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(holder, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  ASSERT_EQ(::listen(holder, 1), 0);
  socklen_t length = sizeof(address);
  ASSERT_EQ(::getsockname(holder, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const int port = ntohs(address.sin_port);

  ServerOptions options = OptionsIn(testing::FreshDir("data"));
  options.grpc_address = absl::StrCat("127.0.0.1:", port);
  absl::StatusOr<std::unique_ptr<ReconServer>> server = ReconServer::Start(options);
  ::close(holder);
  ASSERT_FALSE(server.ok());
  EXPECT_EQ(server.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(std::string(server.status().message()), HasSubstr(absl::StrCat(port)));
}

TEST(ReconServerTest, ASecondServerCannotShareAPort) {
  const fs::path dir = testing::FreshDir("");
  testing::RunningServer first = testing::StartServer(OptionsIn(dir / "a"));
  ASSERT_NE(first.server, nullptr);
  ServerOptions second = OptionsIn(dir / "b");
  second.grpc_address = first.address;
  absl::StatusOr<std::unique_ptr<ReconServer>> server = ReconServer::Start(second);
  EXPECT_EQ(server.status().code(), absl::StatusCode::kUnavailable) << "two servers would split the traffic";
}

// Stores a mission that the server died running `deaths` times: each death leaves it RUNNING,
// and the next start's recovery puts it back to PENDING before running it again.
void StoreMissionTheServerDiedRunning(const fs::path& data_dir, const std::string& id, int deaths) {
  auto repository = storage::MissionRepository::Open(data_dir);
  ASSERT_TRUE(repository.ok()) << repository.status();
  v1::Mission mission;
  *mission.mutable_spec() = testing::ShortSpec(2.0);
  ASSERT_TRUE((*repository)->CreateMission(mission, id, "").ok());
  for (int attempt = 1; attempt <= deaths; ++attempt) {
    if (attempt > 1) {
      ASSERT_TRUE((*repository)->RecoverUnfinishedMissions().ok());
    }
    absl::StatusOr<v1::Mission> started = (*repository)->StartAttempt(id);
    ASSERT_TRUE(started.ok()) << started.status();
    ASSERT_EQ(started->attempt_count(), attempt);
  }
}

// Before: a spec that crashed the server ran again on every start, and crashed it again.
TEST(ReconServerTest, AMissionTheServerDiedRunningTwiceIsFailedNotRunAgain) {
  const fs::path data = testing::FreshDir("data");
  ASSERT_NO_FATAL_FAILURE(StoreMissionTheServerDiedRunning(data, "crashes-twice", 2));
  ASSERT_NO_FATAL_FAILURE(StoreMissionTheServerDiedRunning(data, "crashed-once", 1));
  testing::RunningServer running = testing::StartServer(OptionsIn(data));
  ASSERT_NE(running.server, nullptr);

  absl::StatusOr<v1::Mission> failed = running.server->repository().GetMission("crashes-twice");
  ASSERT_TRUE(failed.ok()) << failed.status();
  EXPECT_EQ(failed->state(), v1::Mission::FAILED);
  EXPECT_EQ(failed->attempt_count(), 2);
  EXPECT_THAT(failed->error(), HasSubstr("each of this mission's 2 attempts"));
  EXPECT_EQ(failed->summary().termination_reason(), v1::INTERNAL_ERROR);
  // A watcher gets the completion, as for any ended mission.
  grpc::Status status;
  const std::vector<v1::MissionEvent> events = testing::WatchAll(*running.stub, "missions/crashes-twice", &status);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_FALSE(events.empty());
  EXPECT_TRUE(events.back().has_completion());
  EXPECT_EQ(events.back().completion().state(), v1::Mission::FAILED);

  // One death is not a loop: that mission runs again, to the end.
  const v1::Mission rerun = testing::WaitForEnd(*running.stub, "missions/crashed-once");
  EXPECT_EQ(rerun.state(), v1::Mission::SUCCEEDED) << rerun.error();
  EXPECT_EQ(rerun.attempt_count(), 2);
}

TEST(ReconServerTest, MaxAttemptsOfOneFailsEveryInterruptedMission) {
  const fs::path data = testing::FreshDir("data");
  ASSERT_NO_FATAL_FAILURE(StoreMissionTheServerDiedRunning(data, "crashed-once", 1));
  ServerOptions options = OptionsIn(data);
  options.max_attempts = 1;
  testing::RunningServer running = testing::StartServer(options);
  ASSERT_NE(running.server, nullptr);
  absl::StatusOr<v1::Mission> failed = running.server->repository().GetMission("crashed-once");
  ASSERT_TRUE(failed.ok()) << failed.status();
  EXPECT_EQ(failed->state(), v1::Mission::FAILED);
  EXPECT_THAT(failed->error(), HasSubstr("--max-attempts 1"));
}

}  // namespace
}  // namespace uavrecon::server
