#include "server/watch_queue.h"

#include <algorithm>

namespace uavrecon::server {

bool WatchQueue::Push(const uavrecon::v1::MissionEvent& event) {
  if (event.sequence() <= last_accepted_) return false;
  last_accepted_ = event.sequence();
  if (event.has_completion()) completion_seen_ = true;
  events_.push_back(event);
  if (events_.size() > capacity_) {
    auto oldest_metrics = std::find_if(events_.begin(), events_.end(),
                                       [](const uavrecon::v1::MissionEvent& e) { return e.has_metrics(); });
    // The newest event is never the one dropped, so a watcher always sees the latest sample.
    if (oldest_metrics != events_.end() && oldest_metrics + 1 != events_.end()) {
      events_.erase(oldest_metrics);
      ++dropped_metrics_;
    }
  }
  return true;
}

std::optional<uavrecon::v1::MissionEvent> WatchQueue::Pop() {
  if (events_.empty()) return std::nullopt;
  uavrecon::v1::MissionEvent event = std::move(events_.front());
  events_.pop_front();
  return event;
}

}  // namespace uavrecon::server
