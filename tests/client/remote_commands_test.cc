// The remote commands as a user runs them: a real uavrecon-server process on 127.0.0.1 (port
// chosen by the test), the real CLI binary, exit codes and outputs.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"

namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct Result {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

const std::string kCli = UAVRECON_CLI_PATH;

// Starts uavrecon-server on 127.0.0.1 (ports it picks) with its data and log in `dir` and
// `extra` arguments; returns its gRPC address, "" when it did not start.
std::string StartServerProcess(const fs::path& dir, const std::vector<std::string>& extra,
                               pid_t* pid) {
  *pid = ::fork();
  if (*pid == 0) {
    std::freopen((dir / "server.log").c_str(), "w", stderr);
    std::vector<std::string> arguments = {
        UAVRECON_SERVER_PATH, "--data-dir",  (dir / "data").string(),
        "--grpc-address",     "127.0.0.1:0", "--http-address",
        "127.0.0.1:0"};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (std::string& argument : arguments) argv.push_back(argument.data());
    argv.push_back(nullptr);
    ::execv(UAVRECON_SERVER_PATH, argv.data());
    std::_Exit(127);
  }
  const std::regex listening(R"(uavrecon-server listening on (127\.0\.0\.1:\d+))");
  for (int i = 0; i < 600; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::ifstream log(dir / "server.log");
    std::stringstream text;
    text << log.rdbuf();
    std::smatch match;
    const std::string all = text.str();
    if (std::regex_search(all, match, listening)) return match[1];
  }
  return "";
}

// Runs a shell command; stdout captured, stderr through the file `err` read back.
Result RunShell(const std::string& command, const fs::path& err) {
  Result result;
  FILE* pipe = popen((command + " 2> " + err.string()).c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream file(err);
  std::stringstream text;
  text << file.rdbuf();
  result.err = text.str();
  return result;
}

class RemoteCommandsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::path(::testing::TempDir()) / "remote_cli");
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    address_ = StartServerProcess(*dir_, {"--workers", "2"}, &server_pid_);
    // A short spec: 320x240, the helix for 4 sim seconds.
    Run(kCli + " spec default > " + (*dir_ / "default.json").string());
    nlohmann::json spec = nlohmann::json::parse(std::ifstream(*dir_ / "default.json"));
    spec["camera"]["width_px"] = 320;
    spec["camera"]["height_px"] = 240;
    spec["planner"]["strategy"] = "HELIX";
    spec["limits"]["max_sim_time_s"] = 4.0;
    std::ofstream(*dir_ / "short.json") << spec.dump();
  }
  static void TearDownTestSuite() {
    ::kill(server_pid_, SIGTERM);
    ::waitpid(server_pid_, nullptr, 0);
    delete dir_;
  }
  void SetUp() override { ASSERT_FALSE(address_.empty()) << "server did not start: see " << (*dir_ / "server.log"); }

  static Result Run(const std::string& command) { return RunShell(command, *dir_ / "stderr.txt"); }
  static Result Cli(const std::string& arguments) {
    return Run("UAVRECON_SERVER=" + address_ + " " + kCli + " " + arguments);
  }

  static fs::path* dir_;
  static pid_t server_pid_;
  static std::string address_;
};
fs::path* RemoteCommandsTest::dir_ = nullptr;
pid_t RemoteCommandsTest::server_pid_ = -1;
std::string RemoteCommandsTest::address_;

TEST_F(RemoteCommandsTest, SubmitWatchGetListFetchCompareDelete) {
  const std::string spec = (*dir_ / "short.json").string();
  Result submit = Cli("submit " + spec + " --id cli-one --label sweep=t1 --watch");
  ASSERT_EQ(submit.exit_code, 0) << submit.err;
  EXPECT_EQ(submit.out, "missions/cli-one\n");
  EXPECT_THAT(submit.err, HasSubstr("missions/cli-one SUCCEEDED"));

  Result get = Cli("get cli-one");
  ASSERT_EQ(get.exit_code, 0) << get.err;
  EXPECT_THAT(get.out, HasSubstr("state:       SUCCEEDED"));
  EXPECT_THAT(get.out, HasSubstr("label:       sweep=t1"));
  Result get_json = Cli("get missions/cli-one --json");
  ASSERT_EQ(get_json.exit_code, 0);
  const nlohmann::json mission = nlohmann::json::parse(get_json.out);
  EXPECT_EQ(mission["state"], "SUCCEEDED");

  ASSERT_EQ(Cli("submit " + spec + " --id cli-two --label sweep=t2").exit_code, 0);
  Result watch = Cli("watch cli-two --json");
  ASSERT_EQ(watch.exit_code, 0) << watch.err;
  std::istringstream lines(watch.out);
  std::string line, last;
  int events = 0;
  while (std::getline(lines, line)) {
    EXPECT_TRUE(nlohmann::json::accept(line)) << line;  // one JSON object per line
    last = line;
    ++events;
  }
  EXPECT_GT(events, 3);
  EXPECT_THAT(last, HasSubstr("completion"));

  Result list = Cli("list --label sweep=t1");
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_THAT(list.out, HasSubstr("cli-one"));
  EXPECT_THAT(list.out, ::testing::Not(HasSubstr("cli-two")));
  Result listed = Cli("list --state SUCCEEDED --json");
  ASSERT_EQ(listed.exit_code, 0);
  EXPECT_GE(nlohmann::json::parse(listed.out)["missions"].size(), 2u);

  const fs::path cloud = *dir_ / "cli-one.ply";
  Result fetch = Cli("fetch cli-one -o " + cloud.string());
  ASSERT_EQ(fetch.exit_code, 0) << fetch.err;
  EXPECT_THAT(fetch.err, HasSubstr("sha256"));
  std::ifstream ply(cloud, std::ios::binary);
  std::string magic;
  std::getline(ply, magic);
  EXPECT_EQ(magic, "ply");
  EXPECT_EQ(Cli("fetch cli-one --artifact metrics -o " + (*dir_ / "m.csv").string()).exit_code, 0);
  EXPECT_EQ(Cli("fetch cli-one --artifact colours -o x").exit_code, 2);
  // Issue 22: the CLI printed the server's SHA-256 but never checked the bytes against it.
  // A stored file changed on the server's disk (same size) is now refused, not written.
  {
    const fs::path stored = *dir_ / "data" / "artifacts" / "cli-one" / "metrics.csv";
    std::fstream file(stored, std::ios::in | std::ios::out | std::ios::binary);
    ASSERT_TRUE(file) << stored;
    file.seekp(0);
    file.put('#');
  }
  const fs::path changed = *dir_ / "changed.csv";
  Result corrupted = Cli("fetch cli-one --artifact metrics -o " + changed.string());
  EXPECT_EQ(corrupted.exit_code, 1);
  EXPECT_THAT(corrupted.err, HasSubstr("SHA-256"));
  EXPECT_FALSE(fs::exists(changed));

  Result compare = Cli("compare cli-one cli-two");
  ASSERT_EQ(compare.exit_code, 0) << compare.err;
  EXPECT_THAT(compare.out, HasSubstr("ICP fitness of A against B"));

  EXPECT_EQ(Cli("delete cli-one").exit_code, 0);
  EXPECT_EQ(Cli("get cli-one").exit_code, 5);
}

TEST_F(RemoteCommandsTest, ExitCodesForBadInputUnknownIdsAndNoServer) {
  Result unknown = Cli("get no-such-mission");
  EXPECT_EQ(unknown.exit_code, 5);
  EXPECT_THAT(unknown.err, HasSubstr("no-such-mission"));
  EXPECT_EQ(Cli("cancel no-such-mission").exit_code, 5);

  // A problem the CLI sees itself, and one only the server can see (its files).
  std::ofstream(*dir_ / "bad.json") << R"({"planner": {"voxel_resolution_m": -1}})";
  Result bad = Cli("submit " + (*dir_ / "bad.json").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("planner.voxel_resolution_m"));
  std::ofstream(*dir_ / "escape.json")
      << R"({"scene": {"object": {"shape": "MESH", "mesh": {"path": "/etc/passwd"}}}})";
  Result escape = Cli("submit " + (*dir_ / "escape.json").string());
  EXPECT_EQ(escape.exit_code, 2);
  EXPECT_THAT(escape.err, HasSubstr("scene.object.mesh.path"));

  Result unreachable = Run(kCli + " list --server 127.0.0.1:1 --timeout 2");
  EXPECT_EQ(unreachable.exit_code, 4);
  EXPECT_THAT(unreachable.err, HasSubstr("UAVRECON_SERVER"));
}

TEST_F(RemoteCommandsTest, HealthSaysServingOrUnreachable) {
  Result health = Cli("health");
  EXPECT_EQ(health.exit_code, 0) << health.err;
  EXPECT_EQ(health.out, address_ + ": SERVING\n");
  Result json = Cli("health --json");
  ASSERT_EQ(json.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(json.out)["status"], "SERVING");
  // A named service the server does not register: gRPC answers NOT_FOUND, so not healthy.
  EXPECT_EQ(Cli("health --service no.such.Service").exit_code, 4);
  Result dead = Run(kCli + " health --server 127.0.0.1:1 --timeout 1");
  EXPECT_EQ(dead.exit_code, 4);
  EXPECT_THAT(dead.err, HasSubstr("127.0.0.1:1"));
}

// A sweep three ways: submitted to the server; run index by index as cluster tasks would, then
// imported; both reports agree exactly (missions are deterministic per spec and seed).
TEST_F(RemoteCommandsTest, SweepThroughTheServerAndThroughRunIndexPlusImportAgree) {
  const fs::path sweep = *dir_ / "sweep.json";
  std::ofstream(sweep) << R"({"name": "cli-sweep", "base_spec": "short.json", "trials": 1,
      "grid": {"planner.angular_velocity_rad_s": [0.2, 0.3]}, "icp_reference": "angular_velocity_rad_s=0.2"})";
  Result count = Cli("sweep count " + sweep.string());
  ASSERT_EQ(count.exit_code, 0) << count.err;
  EXPECT_EQ(count.out, "2\n");
  Result submit = Cli("sweep submit " + sweep.string());
  ASSERT_EQ(submit.exit_code, 0) << submit.err;
  EXPECT_EQ(submit.out, "cli-sweep\n");
  EXPECT_THAT(submit.err, HasSubstr("2 missions created, 0 already there"));
  EXPECT_THAT(Cli("sweep submit " + sweep.string()).err, HasSubstr("0 missions created, 2 already there"));

  bool ended = false;
  for (int i = 0; i < 600 && !ended; ++i) {
    const nlohmann::json listed = nlohmann::json::parse(Cli("list --label sweep=cli-sweep --json").out);
    ended = listed["missions"].size() == 2;
    for (const auto& m : listed["missions"]) ended = ended && (m["state"] == "SUCCEEDED" || m["state"] == "FAILED");
    if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ASSERT_TRUE(ended) << "the sweep's missions did not end";
  Result server_report = Cli("sweep report cli-sweep --json --out " + (*dir_ / "report").string());
  ASSERT_EQ(server_report.exit_code, 0) << server_report.err;
  const nlohmann::json from_server = nlohmann::json::parse(server_report.out);
  ASSERT_EQ(from_server["points"].size(), 2u);
  EXPECT_EQ(from_server["points"][0]["succeeded"], 1);
  EXPECT_EQ(from_server["points"][1]["icp_fitness"]["count"], 1);  // against the 0.2 rad/s point
  EXPECT_GT(from_server["points"][1]["icp_fitness"]["mean"].get<double>(), 0.5);
  for (const char* file : {"report.md", "report.csv", "report.json", "report.svg"}) {
    EXPECT_TRUE(fs::exists(*dir_ / "report" / file)) << file;
  }

  const fs::path results = *dir_ / "results";
  for (int index : {0, 1}) {
    Result task = Run(kCli + " sweep run-index " + sweep.string() + " --sweep-id cli-cluster --out " + results.string() +
                      " --index " + std::to_string(index));
    ASSERT_EQ(task.exit_code, 0) << task.err;
  }
  EXPECT_TRUE(fs::exists(results / "cli-cluster-001" / "labels.json"));
  EXPECT_EQ(Run(kCli + " sweep run-index " + sweep.string() + " --out " + results.string() + " --index 2").exit_code, 2);
  const std::string folders = (results / "cli-cluster-000").string() + " " + (results / "cli-cluster-001").string();
  Result import = Cli("import " + folders);
  ASSERT_EQ(import.exit_code, 0) << import.err;
  EXPECT_THAT(import.out, HasSubstr("missions/cli-cluster-000 SUCCEEDED"));
  Result again = Cli("import " + folders);
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_THAT(again.err, HasSubstr("2 already there"));
  EXPECT_EQ(Cli("import " + (*dir_ / "no-such-folder").string()).exit_code, 2);

  Result cluster_report = Cli("sweep report cli-cluster --json");
  ASSERT_EQ(cluster_report.exit_code, 0) << cluster_report.err;
  EXPECT_EQ(nlohmann::json::parse(cluster_report.out), from_server);
  EXPECT_EQ(Cli("sweep report no-such-sweep").exit_code, 5);
}

// `compare` with two folders compares locally (no server is asked: --server points nowhere).
TEST_F(RemoteCommandsTest, LocalCompareStillTakesResultFolders) {
  Result help = Run(kCli + " compare --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out, HasSubstr("result folders"));
  EXPECT_THAT(help.out, HasSubstr("ids of stored missions"));
  const std::string spec = (*dir_ / "short.json").string();
  const fs::path a = *dir_ / "local-a", b = *dir_ / "local-b";
  ASSERT_EQ(Run(kCli + " run --spec " + spec + " --out " + a.string()).exit_code, 0);
  ASSERT_EQ(Run(kCli + " run --spec " + spec + " --seed 2 --out " + b.string()).exit_code, 0);
  Result compare = Run(kCli + " compare " + a.string() + " " + b.string() + " --server 127.0.0.1:1");
  ASSERT_EQ(compare.exit_code, 0) << compare.err;
  EXPECT_THAT(compare.out, HasSubstr("ICP fitness of A against B"));
  fs::create_directories(*dir_ / "empty-folder");
  Result incomplete = Run(kCli + " compare " + a.string() + " " + (*dir_ / "empty-folder").string());
  EXPECT_EQ(incomplete.exit_code, 2);
  EXPECT_THAT(incomplete.err, HasSubstr("empty-folder"));
}

TEST_F(RemoteCommandsTest, EvaluateRescoresBothModelsOfAResultFolderAsTheMissionDidWithRegions) {
  const std::string spec = (*dir_ / "short.json").string();
  const fs::path run = *dir_ / "evaluate-run";
  ASSERT_EQ(Run(kCli + " run --spec " + spec + " --out " + run.string()).exit_code, 0);
  Result evaluated = Run(kCli + " evaluate " + run.string() + " --bands 3 --json");
  ASSERT_EQ(evaluated.exit_code, 0) << evaluated.err;
  const auto json = nlohmann::json::parse(evaluated.out);
  // The same crop, ground truth and metric as the mission: the summary's recall exactly.
  EXPECT_EQ(json["recall"].get<double>(), json["summary_recall"].get<double>());
  ASSERT_EQ(json["regions"].size(), 4u);  // top + 3 bands of the cylinder's wall
  EXPECT_EQ(json["regions"][0]["region"], "top");
  double shares = 0, weighted = 0;
  for (const auto& region : json["regions"]) {
    shares += region["share"].get<double>();
    weighted += region["share"].get<double>() * region["recall"].get<double>();
  }
  EXPECT_NEAR(shares, 1.0, 1e-9);
  // Regions partition the samples, so their recalls average to the overall one.
  EXPECT_NEAR(weighted, json["recall"].get<double>(), 1e-9);
  // The dense model (on by default) is scored the same way, under "dense", and agrees with
  // the summary's dense recall exactly; on this short flight it already covers more.
  ASSERT_TRUE(fs::exists(run / "dense_cloud.ply"));
  ASSERT_TRUE(json.contains("dense")) << evaluated.out;
  const auto& dense = json["dense"];
  EXPECT_EQ(dense["recall"].get<double>(), dense["summary_recall"].get<double>());
  EXPECT_GT(dense["recall"].get<double>(), json["recall"].get<double>());
  ASSERT_EQ(dense["regions"].size(), 4u);
  double dense_weighted = 0;
  for (const auto& region : dense["regions"]) {
    dense_weighted += region["share"].get<double>() * region["recall"].get<double>();
  }
  EXPECT_NEAR(dense_weighted, dense["recall"].get<double>(), 1e-9);
  Result table = Run(kCli + " evaluate " + run.string());
  EXPECT_EQ(table.exit_code, 0);
  EXPECT_THAT(table.out, HasSubstr("recall lost"));
  EXPECT_THAT(table.out, HasSubstr("dense model:"));
  EXPECT_THAT(table.out, HasSubstr("dense recall"));
  // A dense cloud that does not parse is an error naming the file, not a silent sparse-only score.
  const fs::path broken = *dir_ / "evaluate-broken";
  fs::create_directories(broken);
  fs::copy_file(run / "spec.json", broken / "spec.json");
  fs::copy_file(run / "cloud.ply", broken / "cloud.ply");
  std::ofstream(broken / "dense_cloud.ply") << "ply\nformat binary_little_endian 1.0\nelement vertex 9\n";
  Result corrupt = Run(kCli + " evaluate " + broken.string());
  EXPECT_EQ(corrupt.exit_code, 2);
  EXPECT_THAT(corrupt.err, HasSubstr("dense_cloud.ply"));
  fs::create_directories(*dir_ / "no-results");
  Result missing = Run(kCli + " evaluate " + (*dir_ / "no-results").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("spec.json"));
}

// A server with bearer tokens and TLS (issue 22): the CLI sends the token from --token or
// UAVRECON_TOKEN and trusts the server's certificate with --tls-ca.
class RemoteAuthTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::path(::testing::TempDir()) / "remote_cli_auth");
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    std::ofstream(*dir_ / "tokens.txt")
        << "read-token-0123456789 read\nfull-token-0123456789 full\n";
    address_ = StartServerProcess(
        *dir_,
        {"--workers", "1", "--auth-tokens", (*dir_ / "tokens.txt").string(), "--tls-cert",
         kTlsData + "/server_cert.pem", "--tls-key", kTlsData + "/server_key.pem"},
        &server_pid_);
    // The certificate names localhost and 127.0.0.1.
  }
  static void TearDownTestSuite() {
    ::kill(server_pid_, SIGTERM);
    ::waitpid(server_pid_, nullptr, 0);
    delete dir_;
  }
  void SetUp() override {
    ASSERT_FALSE(address_.empty()) << "server did not start: see " << (*dir_ / "server.log");
  }
  static Result Cli(const std::string& arguments) {
    return RunShell(
        kCli + " --server " + address_ + " --tls-ca " + kTlsData + "/server_cert.pem " + arguments,
        *dir_ / "stderr.txt");
  }

  static inline const std::string kTlsData = UAVRECON_TLS_TESTDATA;
  static inline fs::path* dir_ = nullptr;
  static inline pid_t server_pid_ = -1;
  static inline std::string address_;
};

TEST_F(RemoteAuthTest, NoTokenIsRefusedWithItsOwnExitCode) {
  Result list = Cli("list");
  EXPECT_EQ(list.exit_code, 6);
  EXPECT_THAT(list.err, HasSubstr("UAVRECON_TOKEN"));
  EXPECT_EQ(Cli("--token unknown-token-0123456789 list").exit_code, 6);
}

TEST_F(RemoteAuthTest, ATokenFromTheEnvironmentOrTheFlagIsSent) {
  Result listed = RunShell("UAVRECON_TOKEN=read-token-0123456789 " + kCli + " list --server " +
                               address_ + " --tls-ca " + kTlsData + "/server_cert.pem",
                           *dir_ / "stderr.txt");
  EXPECT_EQ(listed.exit_code, 0) << listed.err;
  Result refused = Cli("--token read-token-0123456789 delete some-mission");
  EXPECT_EQ(refused.exit_code, 6);
  EXPECT_THAT(refused.err, HasSubstr("'full' token"));
  EXPECT_EQ(Cli("delete some-mission --token full-token-0123456789").exit_code, 5)
      << "authorised: not found";
  EXPECT_EQ(Cli("health").exit_code, 0) << "the health service needs no token";
}

TEST_F(RemoteAuthTest, PlaintextToATlsServerIsUnreachable) {
  Result plain =
      RunShell(kCli + " list --timeout 5 --server " + address_ + " --token full-token-0123456789",
               *dir_ / "stderr.txt");
  EXPECT_EQ(plain.exit_code, 4);
}

}  // namespace
