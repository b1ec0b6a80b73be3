// The watcher's half of EventHub's ordering contract, shared by WatchMission (gRPC) and the
// SSE stream (HTTP): subscribe first, read the stored history second, and hold back live
// events that arrive while the history is being read, so the history (older sequences)
// enters the WatchQueue before them and nothing is lost or repeated.
//
// Not thread-safe: the owner calls every method under its own mutex, including from its
// EventSubscriber::OnLiveEvent.
#ifndef UAVRECON_SERVER_REPLAY_BUFFER_H_
#define UAVRECON_SERVER_REPLAY_BUFFER_H_

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "absl/functional/function_ref.h"
#include "absl/status/statusor.h"
#include "server/event_hub.h"
#include "server/watch_queue.h"
#include "storage/mission_repository.h"

namespace uavrecon::server {

class ReplayBuffer {
 public:
  ReplayBuffer(int64_t after_sequence, size_t capacity) : after_sequence_(after_sequence), queue_(after_sequence, capacity) {}

  // Subscribes `subscriber` to the mission on `hub`, then reads the stored history after the
  // buffer's sequence. Call without the owner's mutex held (the hub may deliver at once);
  // then, under it, pass the result to FinishReplay.
  absl::StatusOr<std::vector<uavrecon::v1::MissionEvent>> SubscribeThenReadHistory(
      storage::MissionRepository& repository, EventHub& hub, const std::string& mission_id,
      EventSubscriber* subscriber) const;

  // The whole set-up both watchers use: SubscribeThenReadHistory (call without `owner_mutex`
  // held), then, under `owner_mutex`, FinishReplay of the history and `then(status)`: OK with
  // the history queued, or the error that kept the history from being read (nothing queued;
  // the subscription stays, and the owner unsubscribes as always).
  void Start(storage::MissionRepository& repository, EventHub& hub, const std::string& mission_id,
             EventSubscriber* subscriber, std::mutex& owner_mutex,
             absl::FunctionRef<void(const absl::Status& history)> then);

  // The history has been read: it enters the queue, then the live events held back meanwhile.
  void FinishReplay(const std::vector<uavrecon::v1::MissionEvent>& history);

  // A live event: held back while replaying, queued otherwise. True when it was queued.
  bool OnLive(const uavrecon::v1::MissionEvent& event);

  WatchQueue& queue() { return queue_; }

 private:
  int64_t after_sequence_;
  WatchQueue queue_;
  bool replaying_ = true;
  std::vector<uavrecon::v1::MissionEvent> held_back_;
};

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_REPLAY_BUFFER_H_
