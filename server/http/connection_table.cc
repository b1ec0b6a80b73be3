#include "server/http/connection_table.h"

namespace uavrecon::server::http {

bool ConnectionTable::Admit(const std::string& client) {
  std::lock_guard<std::mutex> lock(mutex_);
  int& open = open_[client];
  if (open >= max_per_client_) {
    if (open == 0) open_.erase(client);
    return false;
  }
  ++open;
  return true;
}

void ConnectionTable::Release(const std::string& client) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = open_.find(client);
  if (it == open_.end()) return;
  if (--it->second <= 0) open_.erase(it);
}

int ConnectionTable::OpenConnectionsOf(const std::string& client) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = open_.find(client);
  return it == open_.end() ? 0 : it->second;
}

}  // namespace uavrecon::server::http
