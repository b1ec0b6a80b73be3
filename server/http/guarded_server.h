// An httplib::Server that owns the life of each connection, so that slow or idle clients
// cannot take the HTTP API away from everyone else (issue 22, finding 5):
//
// - a per-client cap: a client address holding `max_connections_per_client` connections gets
//   429 on the next one, so one address can never hold every thread of the pool;
// - a read deadline per request: the request line, headers and body must arrive within
//   `request_read_deadline` of the request's first byte, however slowly they trickle (the
//   per-recv timeout of cpp-httplib alone lets a client that sends a byte every few seconds
//   hold a thread forever);
// - an idle timeout between requests on a kept-alive connection (a new connection must start
//   its first request within the read deadline);
// - optional TLS (OpenSSL), with the handshake under the same deadline.
//
// cpp-httplib parses and routes (Server::process_request); this class replaces only its
// socket loop (the private virtual process_and_close_socket) and its socket stream. What is
// left to a reverse proxy: many addresses at once (a distributed attack), rate limits.
#ifndef UAVRECON_SERVER_HTTP_GUARDED_SERVER_H_
#define UAVRECON_SERVER_HTTP_GUARDED_SERVER_H_

#include <httplib.h>

#include <memory>

#include "server/http/connection_table.h"

namespace uavrecon::server::http {

class GuardedServer final : public httplib::Server {
 public:
  // `tls`: an SSL_CTX with certificate and key loaded, or null for plain HTTP; shared, kept
  // alive by the server. Preconditions: limits as checked by ValidateHttpOptions.
  GuardedServer(const ConnectionLimits& limits, std::shared_ptr<SSL_CTX> tls);

 private:
  bool process_and_close_socket(socket_t sock) override;

  const ConnectionLimits limits_;
  std::shared_ptr<SSL_CTX> tls_;
  ConnectionTable connections_;
};

}  // namespace uavrecon::server::http

#endif  // UAVRECON_SERVER_HTTP_GUARDED_SERVER_H_
