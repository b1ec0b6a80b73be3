#include "server/event_hub.h"

#include <algorithm>

namespace uavrecon::server {

void EventHub::Subscribe(const std::string& mission_id, EventSubscriber* subscriber) {
  std::lock_guard lock(mutex_);
  subscribers_[mission_id].push_back(subscriber);
}

void EventHub::Unsubscribe(const std::string& mission_id, EventSubscriber* subscriber) {
  std::lock_guard lock(mutex_);
  auto it = subscribers_.find(mission_id);
  if (it == subscribers_.end()) return;
  std::erase(it->second, subscriber);
  if (it->second.empty()) subscribers_.erase(it);
}

void EventHub::Publish(const std::string& mission_id, const uavrecon::v1::MissionEvent& event) {
  std::lock_guard lock(mutex_);
  auto it = subscribers_.find(mission_id);
  if (it == subscribers_.end()) return;
  for (EventSubscriber* subscriber : it->second) subscriber->OnLiveEvent(event);
}

int EventHub::SubscriberCount(const std::string& mission_id) {
  std::lock_guard lock(mutex_);
  auto it = subscribers_.find(mission_id);
  return it == subscribers_.end() ? 0 : static_cast<int>(it->second.size());
}

}  // namespace uavrecon::server
