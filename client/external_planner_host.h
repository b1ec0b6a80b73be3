// The planner side of an embedded EXTERNAL run (`uavrecon run --planner external`, issue 21,
// docs/planner-api.md): a gRPC server offering only PlannerLink on a loopback port, one slot
// for the run, and optionally the planner as a child process. The child (`/bin/sh -c
// COMMAND`) gets the address, the mission name and a token made for this run in its
// environment (UAVRECON_PLANNER_ADDRESS, UAVRECON_PLANNER_MISSION, UAVRECON_PLANNER_TOKEN),
// which the Python package's uavrecon.planner.run() reads; its stdout goes to our stderr (our
// stdout may carry --json). A call without the token is UNAUTHENTICATED, so another local user
// cannot drive the run.
#ifndef UAVRECON_CLIENT_EXTERNAL_PLANNER_HOST_H_
#define UAVRECON_CLIENT_EXTERNAL_PLANNER_HOST_H_

#include <grpcpp/grpcpp.h>
#include <sys/types.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "absl/status/statusor.h"
#include "server/planner_link/planner_link_service.h"
#include "server/planner_link/planner_slot.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::client {

struct ExternalPlannerArgs {
  std::string command;  // started as the planner (may be empty when `listen` is set)
  std::string listen;   // "127.0.0.1:PORT" to listen on; empty: an ephemeral loopback port
};

class ExternalPlannerHost {
 public:
  // The mission's name for the planner is "missions/local". INVALID_ARGUMENT when `args` has
  // neither a command nor a listen address or the address is not loopback; UNAVAILABLE when
  // the port cannot be bound; INTERNAL when the command cannot be started. Without a command
  // it prints on stderr how to start a planner against it.
  static absl::StatusOr<std::unique_ptr<ExternalPlannerHost>> Start(
      const uavrecon::v1::ExternalPlannerSpec& rules, const ExternalPlannerArgs& args);
  ~ExternalPlannerHost();

  planner::ExternalPlannerLink* link() { return slot_.get(); }
  const std::string& address() const { return address_; }

  // The mission ended: `closing` goes to the planner, the child gets 10 s to exit (then
  // SIGKILL), the server stops. Idempotent.
  void Finish(const uavrecon::v1::PlannerClosing& closing);

 private:
  ExternalPlannerHost() = default;
  absl::Status StartChild(const std::string& command);

  std::string token_;
  std::string address_;
  std::shared_ptr<server::PlannerSlot> slot_;
  std::unique_ptr<server::PlannerLinkService> service_;
  std::unique_ptr<grpc::Server> server_;
  pid_t child_ = -1;
  std::thread child_watch_;  // waits for the child; detaches the slot when it exits
  std::shared_ptr<std::atomic<bool>> child_exited_ = std::make_shared<std::atomic<bool>>(false);
  bool finished_ = false;
};

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_EXTERNAL_PLANNER_HOST_H_
