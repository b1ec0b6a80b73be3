#include "client/external_planner_host.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <fstream>
#include <iostream>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

extern char** environ;

namespace uavrecon::client {
namespace v1 = ::uavrecon::v1;
namespace {

constexpr char kMissionId[] = "local";

// 32 characters of RFC 6750's token alphabet from the kernel's random source.
absl::StatusOr<std::string> MakeToken() {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
  std::ifstream random("/dev/urandom", std::ios::binary);
  unsigned char bytes[32];
  if (!random.read(reinterpret_cast<char*>(bytes), sizeof(bytes))) {
    return absl::InternalError("cannot read /dev/urandom for the planner's token");
  }
  std::string token;
  for (unsigned char b : bytes) token.push_back(kAlphabet[b % 64]);
  return token;
}

std::string DescribeExit(int status) {
  if (WIFEXITED(status)) return absl::StrCat("exited with status ", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return absl::StrCat("was killed by signal ", WTERMSIG(status));
  return "ended";
}

}  // namespace

absl::StatusOr<std::unique_ptr<ExternalPlannerHost>> ExternalPlannerHost::Start(
    const v1::ExternalPlannerSpec& rules, const ExternalPlannerArgs& args) {
  if (args.command.empty() && args.listen.empty()) {
    return absl::InvalidArgumentError(
        "planner.strategy EXTERNAL needs a planner: --planner-command CMD (started for the run) or "
        "--planner-listen "
        "127.0.0.1:PORT (started by you)");
  }
  const std::string listen = args.listen.empty() ? "127.0.0.1:0" : args.listen;
  if (!absl::StartsWith(listen, "127.0.0.1:") && !absl::StartsWith(listen, "[::1]:") &&
      !absl::StartsWith(listen, "localhost:")) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--planner-listen must be a loopback address (127.0.0.1:PORT), got \"", listen, "\""));
  }
  std::unique_ptr<ExternalPlannerHost> host(new ExternalPlannerHost());
  absl::StatusOr<std::string> token = MakeToken();
  if (!token.ok()) return token.status();
  host->token_ = *token;
  host->slot_ = std::make_shared<server::PlannerSlot>(kMissionId, rules, nullptr);
  // The run's one token, checked as the server checks its own (digest, constant time).
  absl::StatusOr<server::auth::TokenTable> tokens =
      server::auth::TokenTable::Parse(absl::StrCat(host->token_, " full\n"), "the run's planner token");
  if (!tokens.ok()) return tokens.status();
  host->service_ = std::make_unique<server::PlannerLinkService>(
      std::make_shared<const server::auth::TokenTable>(*std::move(tokens)), nullptr);
  host->service_->Add(host->slot_);
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(listen, grpc::InsecureServerCredentials(), &port);
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.RegisterService(host->service_.get());
  host->server_ = builder.BuildAndStart();
  if (host->server_ == nullptr || port == 0)
    return absl::UnavailableError(absl::StrCat("cannot listen on ", listen));
  host->address_ = absl::StrCat(listen.substr(0, listen.rfind(':')), ":", port);
  if (!args.command.empty()) {
    if (absl::Status started = host->StartChild(args.command); !started.ok()) return started;
  } else {
    std::cerr << "waiting for a planner: UAVRECON_PLANNER_ADDRESS=" << host->address_
              << " UAVRECON_PLANNER_MISSION=missions/" << kMissionId
              << " UAVRECON_PLANNER_TOKEN=" << host->token_
              << " (planner.external.connect_timeout_s " << rules.connect_timeout_s() << " s)\n";
  }
  return host;
}

absl::Status ExternalPlannerHost::StartChild(const std::string& command) {
  std::vector<std::string> variables = {
      absl::StrCat("UAVRECON_PLANNER_ADDRESS=", address_),
      absl::StrCat("UAVRECON_PLANNER_MISSION=missions/", kMissionId),
      absl::StrCat("UAVRECON_PLANNER_TOKEN=", token_)};
  std::vector<char*> environment;
  for (char** e = environ; *e != nullptr; ++e) {
    if (!absl::StartsWith(*e, "UAVRECON_PLANNER_")) environment.push_back(*e);
  }
  for (std::string& v : variables) environment.push_back(v.data());
  environment.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  std::string shell = "/bin/sh", flag = "-c", line = command;
  char* argv[] = {shell.data(), flag.data(), line.data(), nullptr};
  pid_t pid = -1;
  const int error = posix_spawn(&pid, "/bin/sh", &actions, nullptr, argv, environment.data());
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0)
    return absl::InternalError(absl::StrCat("cannot start the planner command: error ", error));
  child_ = pid;
  std::shared_ptr<server::PlannerSlot> slot = slot_;
  child_watch_ = std::thread([pid, slot, exited = child_exited_] {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    exited->store(true);
    slot->Detach(absl::StrCat("the planner command ", DescribeExit(status)));
  });
  return absl::OkStatus();
}

void ExternalPlannerHost::Finish(const v1::PlannerClosing& closing) {
  if (finished_) return;
  finished_ = true;
  slot_->Close(closing);
  if (child_ > 0) {
    // The child's watcher ends when the child does; it gets 10 s after the closing.
    for (int i = 0; i < 100 && !child_exited_->load(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!child_exited_->load()) {
      std::cerr << "the planner command did not exit within 10 s of the mission's end: killed\n";
      kill(child_, SIGKILL);
    }
    child_watch_.join();
  }
  server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(1));
}

ExternalPlannerHost::~ExternalPlannerHost() {
  if (!finished_) {
    v1::PlannerClosing closing;
    closing.set_state(v1::Mission::FAILED);
    closing.set_error("the run stopped");
    Finish(closing);
  }
}

}  // namespace uavrecon::client
