#include "server/http/guarded_server.h"

#include <csignal>

#include "absl/strings/str_cat.h"
#include "server/http/connection_stream.h"
#include "server/server_log.h"

namespace uavrecon::server::http {
namespace {

// The reply to a connection past the cap, whole (status line, headers, body).
std::string TooManyConnectionsReply(int cap) {
  const std::string body =
      absl::StrCat(R"({"code": "RESOURCE_EXHAUSTED", "message": "this client address has )", cap,
                   R"( connections open, the most the server allows"})");
  return absl::StrCat(
      "HTTP/1.1 429 Too Many Requests\r\nContent-Type: application/json\r\nContent-Length: ",
      body.size(), "\r\nConnection: close\r\n\r\n", body);
}

}  // namespace

GuardedServer::GuardedServer(const ConnectionLimits& limits, std::shared_ptr<SSL_CTX> tls)
    : limits_(limits), tls_(std::move(tls)), connections_(limits.max_connections_per_client) {
  // OpenSSL writes with write(2), which raises SIGPIPE on a socket the client closed; plain
  // sends pass MSG_NOSIGNAL. (cpp-httplib's constructor ignores it too; this does not rely on it.)
  std::signal(SIGPIPE, SIG_IGN);
  set_keep_alive_max_count(static_cast<size_t>(limits.max_requests_per_connection));
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  ConnectionStream stream(sock, tls_.get(), limits_.write_timeout,
                          [this] { return svr_sock_ == INVALID_SOCKET; });
  std::string client;
  int client_port = 0;
  stream.get_remote_ip_and_port(client, client_port);
  AdmittedConnection admitted(connections_,
                              client);  // counted before the handshake, which takes a thread too
  if (!stream.Handshake(ConnectionStream::Clock::now() + limits_.request_read_deadline))
    return false;
  if (!admitted.admitted()) {
    ServerLog(absl::StrCat("HTTP connection from ", client, " refused: it has ",
                           limits_.max_connections_per_client, " open"));
    const std::string reply = TooManyConnectionsReply(limits_.max_connections_per_client);
    stream.write(reply.data(), reply.size());
    return false;
  }
  std::chrono::milliseconds wait = limits_.request_read_deadline;  // for the first request
  bool ok = false;
  for (int served = 0; served < limits_.max_requests_per_connection; ++served) {
    if (!stream.WaitForRequest(wait)) break;
    stream.set_read_deadline(ConnectionStream::Clock::now() + limits_.request_read_deadline);
    bool connection_closed = false;
    const bool last = served + 1 == limits_.max_requests_per_connection;
    ok = process_request(stream, last, connection_closed,
                         [&stream](httplib::Request& req) { req.ssl = stream.ssl(); });
    if (!ok || connection_closed || stream.read_timed_out()) break;
    wait = limits_.idle_timeout;
  }
  return ok;
}

}  // namespace uavrecon::server::http
