#include "server/http/sse_stream.h"

#include "absl/strings/str_cat.h"
#include "server/http/json.h"

namespace uavrecon::server::http {
namespace v1 = ::uavrecon::v1;

SseStream::SseStream(storage::MissionRepository* repository, EventHub* hub, std::string mission_id,
                     int64_t after_sequence, size_t queue_capacity)
    : hub_(hub), mission_id_(std::move(mission_id)), queue_(after_sequence, queue_capacity) {
  hub_->Subscribe(mission_id_, this);
  subscribed_ = true;
  absl::StatusOr<std::vector<v1::MissionEvent>> history = repository->ListEvents(mission_id_, after_sequence, 1 << 30);
  std::lock_guard lock(mutex_);
  replaying_ = false;
  if (!history.ok()) {
    error_ = std::string(history.status().message());
    finished_ = true;
    return;
  }
  for (const v1::MissionEvent& event : *history) queue_.Push(event);
  for (const v1::MissionEvent& event : live_backlog_) queue_.Push(event);
  live_backlog_.clear();
}

SseStream::~SseStream() { Close(); }

void SseStream::Close() {
  bool was_subscribed = false;
  {
    std::lock_guard lock(mutex_);
    was_subscribed = subscribed_;
    subscribed_ = false;
    finished_ = true;
  }
  if (was_subscribed) hub_->Unsubscribe(mission_id_, this);
  ready_.notify_all();
}

void SseStream::OnLiveEvent(const v1::MissionEvent& event) {
  {
    std::lock_guard lock(mutex_);
    if (replaying_) {
      live_backlog_.push_back(event);
      return;
    }
    queue_.Push(event);
  }
  ready_.notify_all();
}

std::optional<std::string> SseStream::NextChunk(std::chrono::milliseconds idle) {
  std::unique_lock lock(mutex_);
  ready_.wait_for(lock, idle, [this] { return !queue_.empty() || finished_; });
  if (queue_.empty()) {
    if (finished_) return std::nullopt;
    return std::string(": keep-alive\n\n");
  }
  std::string chunk;
  bool completed = false;
  while (std::optional<v1::MissionEvent> event = queue_.Pop()) {
    absl::StrAppend(&chunk, "id: ", event->sequence(), "\ndata: ", ToJson(*event), "\n\n");
    if (event->has_completion()) completed = true;
  }
  if (completed) finished_ = true;
  return chunk;
}

}  // namespace uavrecon::server::http
