#include "server/planner_link/planner_slot.h"

#include <chrono>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace uavrecon::server {
namespace v1 = ::uavrecon::v1;
namespace {

constexpr std::chrono::milliseconds kPollInterval(50);

}  // namespace

PlannerSlot::PlannerSlot(std::string mission_id, const v1::ExternalPlannerSpec& rules,
                         std::function<bool()> cancelled)
    : mission_id_(std::move(mission_id)),
      connect_timeout_s_(rules.connect_timeout_s()),
      answer_timeout_s_(rules.answer_timeout_s()),
      cancelled_(std::move(cancelled)) {}

absl::Status PlannerSlot::WaitFor(std::unique_lock<std::mutex>& lock,
                                  const std::function<bool()>& ready, double timeout_s,
                                  const char* what) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeout_s));
  while (!ready()) {
    if (detached_) return absl::UnavailableError(detach_reason_);
    if (cancelled_ && cancelled_())
      return absl::CancelledError(absl::StrCat("cancelled while waiting for ", what));
    if (std::chrono::steady_clock::now() >= deadline) {
      return absl::DeadlineExceededError(absl::StrFormat("no %s within %g s", what, timeout_s));
    }
    changed_.wait_for(lock, kPollInterval);
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> PlannerSlot::Open(const v1::PlannerSession& session) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (absl::Status s = WaitFor(
          lock, [this] { return attached_; }, connect_timeout_s_,
          "planner attached (planner.external.connect_timeout_s)");
      !s.ok()) {
    return s;
  }
  if (detached_) return absl::UnavailableError(detach_reason_);
  *outbox_.emplace_back().mutable_session() = session;
  changed_.notify_all();
  return planner_name_;
}

absl::StatusOr<v1::PlannerAnswer> PlannerSlot::Exchange(const v1::PlannerObservation& observation) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (detached_) return absl::UnavailableError(detach_reason_);
  answer_.reset();
  *outbox_.emplace_back().mutable_observation() = observation;
  changed_.notify_all();
  if (absl::Status s = WaitFor(
          lock, [this] { return answer_.has_value(); }, answer_timeout_s_,
          "answer (planner.external.answer_timeout_s)");
      !s.ok()) {
    return s;
  }
  v1::PlannerAnswer answer = *std::move(answer_);
  answer_.reset();
  return answer;
}

void PlannerSlot::Close(const v1::PlannerClosing& closing) {
  std::lock_guard<std::mutex> lock(mutex_);
  closed_ = true;
  if (attached_ && !detached_) {
    *outbox_.emplace_back().mutable_closing() = closing;
    // A handler blocked reading an answer the mission no longer waits for.
    if (awaiting_answer_ && context_ != nullptr) context_->TryCancel();
  }
  changed_.notify_all();
}

absl::Status PlannerSlot::Attach(const std::string& planner_name, grpc::ServerContext* context) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (closed_)
    return absl::FailedPreconditionError(absl::StrCat("mission ", mission_id_, " has ended"));
  if (attached_) {
    return absl::AlreadyExistsError(absl::StrCat("mission ", mission_id_,
                                                 " already has a planner (", planner_name_,
                                                 "); one may attach, once"));
  }
  attached_ = true;
  planner_name_ = planner_name;
  context_ = context;
  changed_.notify_all();
  return absl::OkStatus();
}

std::optional<v1::MissionMessage> PlannerSlot::NextForPlanner(
    const std::function<bool()>& stream_cancelled) {
  std::unique_lock<std::mutex> lock(mutex_);
  while (outbox_.empty()) {
    if (closed_ || detached_ || (stream_cancelled && stream_cancelled())) return std::nullopt;
    changed_.wait_for(lock, kPollInterval);
  }
  v1::MissionMessage message = std::move(outbox_.front());
  outbox_.pop_front();
  awaiting_answer_ = message.has_observation();
  return message;
}

void PlannerSlot::Answer(v1::PlannerAnswer answer) {
  std::lock_guard<std::mutex> lock(mutex_);
  awaiting_answer_ = false;
  answer_ = std::move(answer);
  changed_.notify_all();
}

void PlannerSlot::Detach(const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!detached_) detach_reason_ = why;
  detached_ = true;
  awaiting_answer_ = false;
  context_ = nullptr;
  changed_.notify_all();
}

}  // namespace uavrecon::server
