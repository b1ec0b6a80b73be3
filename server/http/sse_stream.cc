#include "server/http/sse_stream.h"

#include "absl/strings/str_cat.h"
#include "proto/json.h"
#include "server/http/json.h"

namespace uavrecon::server::http {
namespace v1 = ::uavrecon::v1;

SseStream::SseStream(storage::MissionRepository* repository, EventHub* hub, std::string mission_id,
                     int64_t after_sequence, size_t queue_capacity)
    : hub_(hub), mission_id_(std::move(mission_id)), replay_(after_sequence, queue_capacity) {
  replay_.Start(*repository, *hub_, mission_id_, this, mutex_, [this](const absl::Status& history) {
    subscribed_ = true;
    if (!history.ok()) {
      error_ = history;
      finished_ = true;
    }
  });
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
    if (!replay_.OnLive(event)) return;
  }
  ready_.notify_all();
}

std::optional<std::string> SseStream::NextChunk(std::chrono::milliseconds idle) {
  std::unique_lock lock(mutex_);
  WatchQueue& queue = replay_.queue();
  ready_.wait_for(lock, idle, [this, &queue] { return !queue.empty() || finished_; });
  if (queue.empty()) {
    if (finished_) return std::nullopt;
    return std::string(": keep-alive\n\n");
  }
  std::string chunk;
  bool completed = false;
  while (std::optional<v1::MissionEvent> event = queue.Pop()) {
    // An event protobuf cannot print goes out as an error event of the same id, so the
    // client sees the gap named instead of a silently missing sequence number.
    absl::StatusOr<std::string> json = proto::MessageToJson(*event);
    absl::StrAppend(&chunk, "id: ", event->sequence(), json.ok() ? "" : "\nevent: error",
                    "\ndata: ", json.ok() ? *json : ErrorJson(json.status()), "\n\n");
    if (event->has_completion()) completed = true;
  }
  if (completed) finished_ = true;
  return chunk;
}

}  // namespace uavrecon::server::http
