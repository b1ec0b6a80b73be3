// One Server-Sent Events stream of a mission's events (GET /api/v1/missions/{id}/events):
// the stored history after `after_sequence`, then live events until the completion, each as
// `id: <sequence>` + `data: <MissionEvent JSON>`, so a browser's EventSource resumes from
// Last-Event-ID without duplicates. Subscribes before reading history (ReplayBuffer); a
// bounded WatchQueue coalesces metrics samples for a slow client.
#ifndef UAVRECON_SERVER_HTTP_SSE_STREAM_H_
#define UAVRECON_SERVER_HTTP_SSE_STREAM_H_

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "server/event_hub.h"
#include "absl/status/status.h"
#include "server/replay_buffer.h"
#include "storage/mission_repository.h"

namespace uavrecon::server::http {

class SseStream : public EventSubscriber {
 public:
  SseStream(storage::MissionRepository* repository, EventHub* hub, std::string mission_id, int64_t after_sequence,
            size_t queue_capacity);
  ~SseStream() override;

  void OnLiveEvent(const uavrecon::v1::MissionEvent& event) override;

  // The next chunk of the stream: the waiting events as SSE records, or a keep-alive comment
  // after `idle` without events. Empty optional: the stream is over (completion sent, or the
  // history could not be read — then `error()` says why).
  std::optional<std::string> NextChunk(std::chrono::milliseconds idle);
  // Why the history could not be read (the store's status); OK otherwise. Set by the
  // constructor only, so it may be read without locking once the stream exists: a gateway
  // answers with it instead of starting an empty stream.
  const absl::Status& error() const { return error_; }

  // Stops live delivery (idempotent).
  void Close();

 private:
  EventHub* hub_;
  const std::string mission_id_;
  std::mutex mutex_;
  std::condition_variable ready_;
  ReplayBuffer replay_;
  bool subscribed_ = false;
  bool finished_ = false;
  absl::Status error_;
};

}  // namespace uavrecon::server::http

#endif  // UAVRECON_SERVER_HTTP_SSE_STREAM_H_
