#include "server/planner_link/planner_link_service.h"

#include <chrono>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "base/utf8.h"
#include "server/auth/call_authorization.h"

namespace uavrecon::server {
namespace v1 = ::uavrecon::v1;
namespace {

// How long an attach waits for a queued mission to start.
constexpr std::chrono::minutes kMaxAttachWait(30);
// A waiting attach is woken by Add; between, it asks check_waiting (the store) this often
// whether the mission is still queued, and looks whether the planner left.
constexpr std::chrono::seconds kAttachRecheck(1);
constexpr size_t kMaxPlannerNameBytes = 100;

grpc::Status ToGrpc(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

}  // namespace

PlannerLinkService::PlannerLinkService(
    std::shared_ptr<const auth::TokenTable> tokens,
    std::function<absl::Status(const std::string&)> check_waiting)
    : tokens_(std::move(tokens)), check_waiting_(std::move(check_waiting)) {}

void PlannerLinkService::Add(std::shared_ptr<PlannerSlot> slot) {
  std::lock_guard<std::mutex> lock(mutex_);
  slots_[slot->mission_id()] = std::move(slot);
  slot_added_.notify_all();
}

void PlannerLinkService::Remove(const std::string& mission_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  slots_.erase(mission_id);
}

absl::StatusOr<std::string> PlannerLinkService::MissionIdOf(const std::string& name) {
  const std::string id = absl::StartsWith(name, "missions/") ? name.substr(9) : name;
  if (id.empty() || id.size() > 128 || id.find('/') != std::string::npos) {
    return absl::InvalidArgumentError(absl::StrCat(
        "attach.mission must be \"missions/ID\" or \"ID\", got \"", name.substr(0, 140), "\""));
  }
  return id;
}

absl::StatusOr<std::shared_ptr<PlannerSlot>> PlannerLinkService::FindSlot(
    const std::string& mission_id, grpc::ServerContext* context) {
  const auto give_up = std::chrono::steady_clock::now() + kMaxAttachWait;
  const auto offered = [&] { return slots_.count(mission_id) > 0; };
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (offered()) return slots_.at(mission_id);
    }
    absl::Status waiting =
        check_waiting_ ? check_waiting_(mission_id)
                       : absl::NotFoundError(absl::StrCat("no EXTERNAL mission ", mission_id,
                                                          " is waiting for a planner"));
    if (!waiting.ok()) return waiting;
    if (context->IsCancelled())
      return absl::CancelledError("the planner left while its mission was queued");
    if (std::chrono::steady_clock::now() >= give_up) {
      return absl::DeadlineExceededError(
          absl::StrCat("mission ", mission_id, " did not start within 30 minutes"));
    }
    std::unique_lock<std::mutex> lock(mutex_);
    if (slot_added_.wait_for(lock, kAttachRecheck, offered)) return slots_.at(mission_id);
  }
}

grpc::Status PlannerLinkService::Connect(
    grpc::ServerContext* context,
    grpc::ServerReaderWriter<v1::MissionMessage, v1::PlannerMessage>* stream) {
  if (absl::Status allowed = auth::AuthorizeCall(tokens_.get(), *context, auth::Access::kFull);
      !allowed.ok()) {
    return ToGrpc(allowed);
  }
  v1::PlannerMessage first;
  if (!stream->Read(&first))
    return grpc::Status(grpc::StatusCode::CANCELLED, "the planner sent nothing");
  if (!first.has_attach()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "the first message must be attach");
  }
  absl::StatusOr<std::string> id = MissionIdOf(first.attach().mission());
  if (!id.ok()) return ToGrpc(id.status());
  absl::StatusOr<std::shared_ptr<PlannerSlot>> slot = FindSlot(*id, context);
  if (!slot.ok()) return ToGrpc(slot.status());
  const std::string name = base::TruncateUtf8(first.attach().planner_name(), kMaxPlannerNameBytes);
  if (absl::Status attached = (*slot)->Attach(name.empty() ? "unnamed" : name, context);
      !attached.ok()) {
    return ToGrpc(attached);
  }
  Carry(**slot, context, stream);
  return grpc::Status::OK;
}

void PlannerLinkService::Carry(
    PlannerSlot& slot, grpc::ServerContext* context,
    grpc::ServerReaderWriter<v1::MissionMessage, v1::PlannerMessage>* stream) {
  const auto cancelled = [context] { return context->IsCancelled(); };
  for (;;) {
    std::optional<v1::MissionMessage> message = slot.NextForPlanner(cancelled);
    if (!message.has_value()) {
      slot.Detach(context->IsCancelled() ? "the planner's stream was cancelled"
                                         : "the mission ended");
      return;
    }
    if (!stream->Write(*message)) {
      slot.Detach("the planner's stream broke (write failed)");
      return;
    }
    if (message->has_closing()) {
      slot.Detach("the mission ended");
      return;
    }
    if (!message->has_observation()) continue;
    v1::PlannerMessage reply;
    if (!stream->Read(&reply)) {
      slot.Detach("the planner disconnected (its stream closed before it answered)");
      return;
    }
    if (!reply.has_answer()) {
      slot.Detach("the planner sent attach again where an answer was due");
      return;
    }
    slot.Answer(std::move(*reply.mutable_answer()));
  }
}

}  // namespace uavrecon::server
