// The bounded per-watcher event buffer: a slow watcher must never slow its mission.
//
// Holds events in sequence order, dropping any sequence at or below the last one accepted
// (history and live delivery overlap). When more than `capacity` events wait, the oldest
// waiting metrics sample is dropped (samples are coalesced: the newer one supersedes it);
// state changes, NBV plans, log lines and the completion are never dropped.
// Not thread-safe; the watcher guards it with its own mutex.
#ifndef UAVRECON_SERVER_WATCH_QUEUE_H_
#define UAVRECON_SERVER_WATCH_QUEUE_H_

#include <cstdint>
#include <deque>
#include <optional>

#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::server {

class WatchQueue {
 public:
  WatchQueue(int64_t after_sequence, size_t capacity) : last_accepted_(after_sequence), capacity_(capacity) {}

  // False when the event was a duplicate (already accepted).
  bool Push(const uavrecon::v1::MissionEvent& event);
  std::optional<uavrecon::v1::MissionEvent> Pop();
  bool empty() const { return events_.empty(); }
  size_t size() const { return events_.size(); }
  // True once the completion event has been accepted.
  bool completion_seen() const { return completion_seen_; }
  int64_t dropped_metrics() const { return dropped_metrics_; }

 private:
  std::deque<uavrecon::v1::MissionEvent> events_;
  int64_t last_accepted_;
  size_t capacity_;
  bool completion_seen_ = false;
  int64_t dropped_metrics_ = 0;
};

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_WATCH_QUEUE_H_
