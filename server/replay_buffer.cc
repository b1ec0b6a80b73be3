#include "server/replay_buffer.h"

namespace uavrecon::server {
namespace v1 = ::uavrecon::v1;

absl::StatusOr<std::vector<v1::MissionEvent>> ReplayBuffer::SubscribeThenReadHistory(
    storage::MissionRepository& repository, EventHub& hub, const std::string& mission_id,
    EventSubscriber* subscriber) const {
  hub.Subscribe(mission_id, subscriber);
  return repository.ListEvents(mission_id, after_sequence_, 1 << 30);
}

void ReplayBuffer::Start(storage::MissionRepository& repository, EventHub& hub, const std::string& mission_id,
                         EventSubscriber* subscriber, std::mutex& owner_mutex,
                         absl::FunctionRef<void(const absl::Status& history)> then) {
  absl::StatusOr<std::vector<v1::MissionEvent>> history =
      SubscribeThenReadHistory(repository, hub, mission_id, subscriber);
  std::lock_guard lock(owner_mutex);
  if (history.ok()) FinishReplay(*history);
  then(history.status());
}

void ReplayBuffer::FinishReplay(const std::vector<v1::MissionEvent>& history) {
  replaying_ = false;
  for (const v1::MissionEvent& event : history) queue_.Push(event);
  for (const v1::MissionEvent& event : held_back_) queue_.Push(event);
  held_back_.clear();
}

bool ReplayBuffer::OnLive(const v1::MissionEvent& event) {
  if (replaying_) {
    held_back_.push_back(event);
    return false;
  }
  queue_.Push(event);
  return true;
}

}  // namespace uavrecon::server
