// httplib::Stream over one accepted socket (non-blocking), plain or TLS, with a deadline on
// every read: reads past the deadline fail as a timeout does. Internal to guarded_server.cc.
#ifndef UAVRECON_SERVER_HTTP_CONNECTION_STREAM_H_
#define UAVRECON_SERVER_HTTP_CONNECTION_STREAM_H_

#include <httplib.h>
#include <openssl/ssl.h>

#include <array>
#include <atomic>
#include <chrono>
#include <functional>

namespace uavrecon::server::http {

class ConnectionStream final : public httplib::Stream {
 public:
  using Clock = std::chrono::steady_clock;

  // Takes the socket (closed by the destructor). `tls` null: plain. `stopping` is polled
  // while waiting, so waits end soon after the server stops.
  ConnectionStream(int fd, SSL_CTX* tls, std::chrono::milliseconds write_timeout,
                   std::function<bool()> stopping);
  ~ConnectionStream() override;
  ConnectionStream(const ConnectionStream&) = delete;
  ConnectionStream& operator=(const ConnectionStream&) = delete;

  // The TLS handshake (true at once for plain), finished before `deadline`.
  bool Handshake(Clock::time_point deadline);
  // Waits until the next request's first byte is readable, at most `timeout`.
  bool WaitForRequest(std::chrono::milliseconds timeout);
  // Reads from now on fail after `deadline`.
  void set_read_deadline(Clock::time_point deadline) { read_deadline_ = deadline; }
  const SSL* ssl() const { return ssl_; }
  // A read failed because the read deadline passed (the connection is to be closed).
  bool read_timed_out() const { return read_timed_out_; }

  bool is_readable() const override;
  bool is_writable() const override;
  ssize_t read(char* ptr, size_t size) override;
  ssize_t write(const char* ptr, size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  socket_t socket() const override { return fd_; }

 private:
  // Until `fd_` is ready for `events` (POLLIN/POLLOUT); false at `until` or when stopping.
  bool Wait(short events, Clock::time_point until) const;
  // Reads what has arrived into buffer_; the byte count, 0 at end of stream, -1 on error or
  // past the read deadline.
  ssize_t Fill();
  // One SSL call with its WANT_READ / WANT_WRITE waits, until `until`.
  template <typename Call>
  int RetrySsl(Call call, Clock::time_point until);

  const int fd_;
  SSL* ssl_ = nullptr;
  const std::chrono::milliseconds write_timeout_;
  const std::function<bool()> stopping_;
  Clock::time_point read_deadline_ = Clock::time_point::max();
  bool read_timed_out_ = false;
  std::array<char, 4096> buffer_{};
  size_t buffer_begin_ = 0;
  size_t buffer_end_ = 0;
};

}  // namespace uavrecon::server::http

#endif  // UAVRECON_SERVER_HTTP_CONNECTION_STREAM_H_
