// The uavrecon-server binary as a process: graceful stop on SIGTERM, and crash safety after
// kill -9 (nothing stored is lost, the interrupted mission runs again to success).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "storage/artifact_files.h"
#include "storage/sqlite_database.h"
#include "tests/server/server_test_support.h"

namespace uavrecon::server {
namespace {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;
using testing::Create;
using testing::Deadline;
using testing::ShortSpec;
using testing::WaitForEnd;

// One uavrecon-server process on an ephemeral port, its log in a file.
class ServerProcess {
 public:
  ServerProcess(const fs::path& data_dir, const fs::path& log, double grace_s = 30.0,
                const std::string& crash_point = "")
      : log_(log) {
    pid_ = ::fork();
    if (pid_ == 0) {
      if (!crash_point.empty()) ::setenv("UAVRECON_TEST_CRASH_POINT", crash_point.c_str(), 1);
      const std::string grace = absl::StrCat(grace_s);
      std::freopen(log.c_str(), "w", stderr);
      ::execl(UAVRECON_SERVER_PATH, UAVRECON_SERVER_PATH, "--data-dir", data_dir.c_str(), "--grpc-address",
              "127.0.0.1:0", "--http-address", "127.0.0.1:0", "--workers", "1", "--grace-period-s", grace.c_str(),
              static_cast<char*>(nullptr));
      std::_Exit(127);
    }
    // The log names the port once the server listens.
    const std::regex listening(R"(uavrecon-server listening on 127\.0\.0\.1:(\d+))");
    for (int i = 0; i < 600 && port_ == 0; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      std::ifstream file(log);
      std::stringstream text;
      text << file.rdbuf();
      const std::string all = text.str();
      for (std::sregex_iterator it(all.begin(), all.end(), listening), end; it != end; ++it) {
        port_ = std::stoi((*it)[1]);
      }
    }
    EXPECT_NE(port_, 0) << "the server did not start; see " << log;
    channel_ = grpc::CreateChannel(absl::StrCat("127.0.0.1:", port_), grpc::InsecureChannelCredentials());
    stub_ = v1::ReconService::NewStub(channel_);
  }
  ~ServerProcess() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  v1::ReconService::Stub& stub() { return *stub_; }
  void Kill(int signal_number) { ::kill(pid_, signal_number); }
  // The exit status, or -1 when it did not exit within `timeout_s`.
  int WaitForExit(double timeout_s) {
    for (int i = 0; i < static_cast<int>(timeout_s * 100); ++i) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        reaped_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }

 private:
  fs::path log_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  int port_ = 0;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::ReconService::Stub> stub_;
};

// Runs uavrecon-server with `arguments` until it exits (at most 60 s) and returns its exit
// status; its stderr goes to `log`.
int RunToExit(const std::vector<std::string>& arguments, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stderr);
    std::vector<char*> argv = {const_cast<char*>(UAVRECON_SERVER_PATH)};
    for (const std::string& argument : arguments)
      argv.push_back(const_cast<char*>(argument.c_str()));
    argv.push_back(nullptr);
    ::execv(UAVRECON_SERVER_PATH, argv.data());
    std::_Exit(127);
  }
  for (int i = 0; i < 6000; ++i) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  return -1;
}

std::string TextOf(const fs::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// Waits until the mission is RUNNING and has stored at least `samples` metrics samples.
void WaitForProgress(v1::ReconService::Stub& stub, const std::string& name, int samples) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::minutes(5));
  v1::WatchMissionRequest request;
  request.set_name(name);
  auto reader = stub.WatchMission(&context, request);
  v1::MissionEvent event;
  int seen = 0;
  while (seen < samples && reader->Read(&event)) seen += event.has_metrics() ? 1 : 0;
  ASSERT_EQ(seen, samples);
  context.TryCancel();
  reader->Finish();
}

TEST(ServerProcessTest, SigtermDuringAMissionExitsZeroWithinTheGracePeriod) {
  const fs::path dir = testing::FreshDir("");
  ServerProcess server(dir / "data", dir / "server.log", /*grace_s=*/1.0);
  v1::Mission mission;
  ASSERT_TRUE(Create(server.stub(), ShortSpec(600.0), &mission, "graceful").ok());
  WaitForProgress(server.stub(), "missions/graceful", 2);
  server.Kill(SIGTERM);
  EXPECT_EQ(server.WaitForExit(/*timeout_s=*/20.0), 0);

  auto repository = storage::MissionRepository::Open(dir / "data");
  ASSERT_TRUE(repository.ok()) << repository.status();
  auto stored = (*repository)->GetMission("graceful");
  ASSERT_TRUE(stored.ok());
  EXPECT_EQ(stored->state(), v1::Mission::CANCELLED);
  EXPECT_THAT(stored->error(), ::testing::HasSubstr("shut down"));
  EXPECT_TRUE((*repository)->GetArtifact("graceful", v1::CLOUD_PLY).ok());
  EXPECT_TRUE((*repository)->CheckIntegrity().ok());
}

TEST(ServerProcessTest, KillNineLosesNothingAndTheInterruptedMissionRunsAgain) {
  const fs::path dir = testing::FreshDir("");
  std::string finished_sha;
  {
    ServerProcess server(dir / "data", dir / "server1.log");
    v1::Mission mission;
    ASSERT_TRUE(Create(server.stub(), ShortSpec(3.0), &mission, "done-before").ok());
    ASSERT_EQ(WaitForEnd(server.stub(), "missions/done-before").state(), v1::Mission::SUCCEEDED);
    finished_sha = testing::Fetch(server.stub(), "missions/done-before", v1::CLOUD_PLY).sha256;
    ASSERT_FALSE(finished_sha.empty());
    ASSERT_TRUE(Create(server.stub(), ShortSpec(8.0), &mission, "interrupted").ok());
    ASSERT_TRUE(Create(server.stub(), ShortSpec(3.0), &mission, "queued").ok());
    WaitForProgress(server.stub(), "missions/interrupted", 2);
    server.Kill(SIGKILL);
    EXPECT_EQ(server.WaitForExit(10.0), 128 + SIGKILL);
  }
  {
    auto db = storage::SqliteDatabase::Open(dir / "data" / "uavrecon.db");
    ASSERT_TRUE(db.ok());
    auto check = (*db)->Prepare("PRAGMA integrity_check;");
    ASSERT_TRUE(check.ok());
    ASSERT_TRUE(*check->Step());
    EXPECT_EQ(check->ColumnText(0), "ok");
  }
  ServerProcess restarted(dir / "data", dir / "server2.log");
  const v1::Mission rerun = WaitForEnd(restarted.stub(), "missions/interrupted");
  EXPECT_EQ(rerun.state(), v1::Mission::SUCCEEDED) << rerun.error();
  EXPECT_EQ(rerun.attempt_count(), 2);
  EXPECT_EQ(WaitForEnd(restarted.stub(), "missions/queued").state(), v1::Mission::SUCCEEDED);
  // The finished mission is intact: same digest, and the file still matches it.
  const testing::Download again = testing::Fetch(restarted.stub(), "missions/done-before", v1::CLOUD_PLY);
  ASSERT_TRUE(again.status.ok());
  EXPECT_EQ(again.sha256, finished_sha);
  EXPECT_EQ(storage::Sha256Hex(again.bytes), finished_sha);
  // The re-run's history starts again at 1 with a note about the restart.
  grpc::Status status;
  const auto events = testing::WatchAll(restarted.stub(), "missions/interrupted", &status);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().sequence(), 1);
  EXPECT_THAT(events.front().log().text(), ::testing::HasSubstr("attempt 2"));
}

// A crash while the results are being written: after the artifact files, before the
// transaction that records them; and just after that transaction.
TEST(ServerProcessTest, CrashWhileWritingResultsLeavesAConsistentStore) {
  for (const std::string point : {"finish:files_written", "finish:committed"}) {
    SCOPED_TRACE(point);
    const fs::path dir = testing::FreshDir(point.substr(7));
    {
      ServerProcess server(dir / "data", dir / "crash.log", 30.0, point);
      v1::Mission mission;
      ASSERT_TRUE(Create(server.stub(), ShortSpec(2.0), &mission, "writing").ok());
      EXPECT_EQ(server.WaitForExit(120.0), 137);
    }
    ServerProcess restarted(dir / "data", dir / "restart.log");
    const v1::Mission mission = WaitForEnd(restarted.stub(), "missions/writing");
    EXPECT_EQ(mission.state(), v1::Mission::SUCCEEDED);
    // Before the commit the mission was still RUNNING: it ran again. After it, it was done.
    EXPECT_EQ(mission.attempt_count(), point == "finish:files_written" ? 2 : 1);
    const testing::Download cloud = testing::Fetch(restarted.stub(), "missions/writing", v1::CLOUD_PLY);
    ASSERT_TRUE(cloud.status.ok());
    EXPECT_EQ(storage::Sha256Hex(cloud.bytes), cloud.sha256);
    grpc::Status status;
    const auto events = testing::WatchAll(restarted.stub(), "missions/writing", &status);
    ASSERT_FALSE(events.empty());
    EXPECT_TRUE(events.back().has_completion());
  }
}

TEST(ServerProcessTest, AnExposedAddressWithoutTokensIsRefusedAtStartUp) {
  const fs::path dir = testing::FreshDir("");
  const fs::path log = dir / "server.log";
  EXPECT_EQ(RunToExit({"--data-dir", (dir / "data").string(), "--grpc-address", "0.0.0.0:0",
                       "--http-address", ""},
                      log),
            2);
  EXPECT_THAT(TextOf(log),
              ::testing::HasSubstr("grpc_address '0.0.0.0:0' is reachable from other machines"));
  EXPECT_EQ(RunToExit({"--data-dir", (dir / "data").string(), "--grpc-address", "127.0.0.1:0",
                       "--http-address", "0.0.0.0:0"},
                      log),
            2);
  EXPECT_THAT(TextOf(log),
              ::testing::HasSubstr("http address '0.0.0.0:0' is reachable from other machines"));
  std::ofstream(dir / "tokens.txt") << "# one bad line\nshort full\n";
  EXPECT_EQ(RunToExit({"--data-dir", (dir / "data").string(), "--auth-tokens",
                       (dir / "tokens.txt").string()},
                      log),
            2);
  EXPECT_THAT(TextOf(log),
              ::testing::HasSubstr("tokens.txt:2: a token must have 16 to 512 characters"));
}

}  // namespace
}  // namespace uavrecon::server
