// The gRPC face of PlannerLink (proto/uavrecon/v1/planner.proto): the planner process opens
// Connect, attaches to a mission by name, and the handler carries the lockstep messages
// between the stream and the mission's PlannerSlot. Used by uavrecon-server (every EXTERNAL
// mission it runs opens a slot here) and by `uavrecon run --planner external` (one slot, on a
// loopback port of its own). Synchronous gRPC API: each connected planner holds one of the
// server's sync threads while its mission runs.
//
// Thread-safe.
#ifndef UAVRECON_SERVER_PLANNER_LINK_PLANNER_LINK_SERVICE_H_
#define UAVRECON_SERVER_PLANNER_LINK_PLANNER_LINK_SERVICE_H_

#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "absl/status/status.h"
#include "server/auth/token_table.h"
#include "server/planner_link/planner_slot.h"
#include "uavrecon/v1/planner.grpc.pb.h"

namespace uavrecon::server {

class PlannerLinkService final : public uavrecon::v1::PlannerLink::Service {
 public:
  // `tokens`: a call needs a `full` token of them, as CreateMission does (null: every call
  // may drive a mission). `check_waiting`: for a mission with no slot yet, OK when it will
  // open one (a queued EXTERNAL mission: the attach waits for it), else the error the attach
  // gets (empty: NOT_FOUND at once).
  PlannerLinkService(std::shared_ptr<const auth::TokenTable> tokens,
                     std::function<absl::Status(const std::string& mission_id)> check_waiting);

  // A mission starts and stops offering its slot (keyed by mission_id()).
  void Add(std::shared_ptr<PlannerSlot> slot);
  void Remove(const std::string& mission_id);

  grpc::Status Connect(grpc::ServerContext* context,
                       grpc::ServerReaderWriter<uavrecon::v1::MissionMessage,
                                                uavrecon::v1::PlannerMessage>* stream) override;

  // "missions/ID" or "ID" -> "ID"; INVALID_ARGUMENT for an empty or malformed name.
  static absl::StatusOr<std::string> MissionIdOf(const std::string& name);

 private:
  // The slot of `mission_id`, waiting while check_waiting says one will open.
  absl::StatusOr<std::shared_ptr<PlannerSlot>> FindSlot(const std::string& mission_id,
                                                        grpc::ServerContext* context);
  // Carries messages until the mission closes the slot or the stream ends.
  void Carry(
      PlannerSlot& slot, grpc::ServerContext* context,
      grpc::ServerReaderWriter<uavrecon::v1::MissionMessage, uavrecon::v1::PlannerMessage>* stream);

  const std::shared_ptr<const auth::TokenTable> tokens_;
  const std::function<absl::Status(const std::string&)> check_waiting_;
  std::mutex mutex_;
  std::condition_variable slot_added_;
  std::map<std::string, std::shared_ptr<PlannerSlot>> slots_;
};

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_PLANNER_LINK_PLANNER_LINK_SERVICE_H_
