// The latest map of each running mission, as PLY bytes, for viewers that show a mission while
// it flies (refreshed every metrics period by the mission executor). Thread-safe.
#ifndef UAVRECON_SERVER_LIVE_CLOUDS_H_
#define UAVRECON_SERVER_LIVE_CLOUDS_H_

#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace uavrecon::server {

class LiveClouds {
 public:
  void Update(const std::string& mission_id, std::string ply_bytes) {
    auto bytes = std::make_shared<const std::string>(std::move(ply_bytes));
    std::lock_guard lock(mutex_);
    latest_[mission_id] = std::move(bytes);
  }
  // Once a mission has ended its stored cloud is the truth.
  void Remove(const std::string& mission_id) {
    std::lock_guard lock(mutex_);
    latest_.erase(mission_id);
  }
  // Null when the mission is not running here.
  std::shared_ptr<const std::string> Latest(const std::string& mission_id) {
    std::lock_guard lock(mutex_);
    auto it = latest_.find(mission_id);
    return it == latest_.end() ? nullptr : it->second;
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const std::string>> latest_;
};

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_LIVE_CLOUDS_H_
