// One mission's end of PlannerLink (proto/uavrecon/v1/planner.proto, docs/planner-api.md): the
// mailbox between the mission thread, which blocks in Open and Exchange (sim time frozen), and
// the gRPC handler thread of the planner's Connect stream, which attaches, carries the
// messages and detaches. Thread-safe: the mission side and the stream side may run on
// different threads; one planner may attach, once.
#ifndef UAVRECON_SERVER_PLANNER_LINK_PLANNER_SLOT_H_
#define UAVRECON_SERVER_PLANNER_LINK_PLANNER_SLOT_H_

#include <grpcpp/server_context.h>

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "sim/planner/external_planner.h"
#include "uavrecon/v1/mission.pb.h"
#include "uavrecon/v1/planner.pb.h"

namespace uavrecon::server {

class PlannerSlot final : public planner::ExternalPlannerLink {
 public:
  // `rules` gives the timeouts (planner.external); `cancelled` (may be empty) is polled while
  // the mission waits, so a cancelled mission stops waiting within kPollInterval.
  PlannerSlot(std::string mission_id, const uavrecon::v1::ExternalPlannerSpec& rules,
              std::function<bool()> cancelled);

  const std::string& mission_id() const { return mission_id_; }

  // Mission side (planner::ExternalPlannerLink).
  absl::StatusOr<std::string> Open(const uavrecon::v1::PlannerSession& session) override;
  absl::StatusOr<uavrecon::v1::PlannerAnswer> Exchange(
      const uavrecon::v1::PlannerObservation& observation) override;
  // The mission ended: `closing` is the last message the planner gets, and the stream ends
  // (a handler waiting for an answer is cancelled). Later attaches are FAILED_PRECONDITION.
  void Close(const uavrecon::v1::PlannerClosing& closing);

  // Stream side. ALREADY_EXISTS when a planner attached before (even one that left),
  // FAILED_PRECONDITION when the mission has ended. `context` is cancelled by Close while
  // the handler waits for an answer; it must stay valid until Detach.
  absl::Status Attach(const std::string& planner_name, grpc::ServerContext* context);
  // The next message for the planner, blocking; nullopt once the slot is closed and drained
  // or `stream_cancelled()` (polled).
  std::optional<uavrecon::v1::MissionMessage> NextForPlanner(
      const std::function<bool()>& stream_cancelled);
  // The planner's answer to the observation last taken by NextForPlanner.
  void Answer(uavrecon::v1::PlannerAnswer answer);
  // The stream ended or broke: the mission's waits fail UNAVAILABLE with `why`.
  void Detach(const std::string& why);

 private:
  // Waits on `ready` until it holds, the deadline passes or the mission is cancelled.
  absl::Status WaitFor(std::unique_lock<std::mutex>& lock, const std::function<bool()>& ready,
                       double timeout_s, const char* what);

  const std::string mission_id_;
  const double connect_timeout_s_;
  const double answer_timeout_s_;
  const std::function<bool()> cancelled_;

  std::mutex mutex_;
  std::condition_variable changed_;
  bool attached_ = false;
  bool detached_ = false;
  bool closed_ = false;
  std::string planner_name_;
  std::string detach_reason_;
  grpc::ServerContext* context_ = nullptr;  // while attached
  bool awaiting_answer_ = false;            // an observation went out, its answer has not come
  std::deque<uavrecon::v1::MissionMessage> outbox_;
  std::optional<uavrecon::v1::PlannerAnswer> answer_;
};

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_PLANNER_LINK_PLANNER_SLOT_H_
