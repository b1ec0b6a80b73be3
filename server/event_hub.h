// Live fan-out of mission events to watchers (WatchMission).
//
// Ordering contract with storage: the publisher stores an event before publishing it. A
// watcher therefore subscribes first and reads the stored history second; every event is
// then either in what it read or delivered to it live (or both: it drops sequences it has
// already sent).
#ifndef UAVRECON_SERVER_EVENT_HUB_H_
#define UAVRECON_SERVER_EVENT_HUB_H_

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::server {

// Receives live events. OnLiveEvent is called under the hub's lock from the mission's thread:
// it must not block (queue and return) and must not call back into the hub.
class EventSubscriber {
 public:
  virtual ~EventSubscriber() = default;
  virtual void OnLiveEvent(const uavrecon::v1::MissionEvent& event) = 0;
};

// Thread-safe.
class EventHub {
 public:
  void Subscribe(const std::string& mission_id, EventSubscriber* subscriber);
  // After this returns, `subscriber` is never called again and may be destroyed.
  void Unsubscribe(const std::string& mission_id, EventSubscriber* subscriber);
  void Publish(const std::string& mission_id, const uavrecon::v1::MissionEvent& event);
  int SubscriberCount(const std::string& mission_id);

 private:
  std::mutex mutex_;
  std::map<std::string, std::vector<EventSubscriber*>, std::less<>> subscribers_;
};

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_EVENT_HUB_H_
