// The limits on HTTP connections, and the table that counts the open connections of each
// client address, so that one client cannot hold every thread of the gateway (slow or idle
// sockets, "slowloris").
#ifndef UAVRECON_SERVER_HTTP_CONNECTION_TABLE_H_
#define UAVRECON_SERVER_HTTP_CONNECTION_TABLE_H_

#include <chrono>
#include <map>
#include <mutex>
#include <string>

namespace uavrecon::server::http {

// What the HTTP face allows one connection and one client (guarded_server.h).
struct ConnectionLimits {
  int max_connections_per_client = 8;
  std::chrono::milliseconds request_read_deadline{10'000};
  std::chrono::milliseconds idle_timeout{5'000};
  std::chrono::milliseconds write_timeout{10'000};  // one send() that makes no progress
  int max_requests_per_connection = 100;
};

// Thread-safe.
class ConnectionTable {
 public:
  // Precondition: max_per_client >= 1.
  explicit ConnectionTable(int max_per_client) : max_per_client_(max_per_client) {}

  // Counts one more connection of `client` (its numeric address) and returns true, or returns
  // false and counts nothing when `client` already holds max_per_client connections.
  bool Admit(const std::string& client);
  // Ends a connection Admit counted. Precondition: Admit(client) returned true before.
  void Release(const std::string& client);
  int OpenConnectionsOf(const std::string& client) const;

 private:
  const int max_per_client_;
  mutable std::mutex mutex_;
  std::map<std::string, int> open_;  // only clients with at least one connection
};

// Admit on construction, Release on destruction when admitted.
class AdmittedConnection {
 public:
  AdmittedConnection(ConnectionTable& table, std::string client)
      : table_(table), client_(std::move(client)), admitted_(table_.Admit(client_)) {}
  ~AdmittedConnection() {
    if (admitted_) table_.Release(client_);
  }
  AdmittedConnection(const AdmittedConnection&) = delete;
  AdmittedConnection& operator=(const AdmittedConnection&) = delete;
  bool admitted() const { return admitted_; }

 private:
  ConnectionTable& table_;
  const std::string client_;
  const bool admitted_;
};

}  // namespace uavrecon::server::http

#endif  // UAVRECON_SERVER_HTTP_CONNECTION_TABLE_H_
