#include "server/http/connection_stream.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <openssl/err.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace uavrecon::server::http {
namespace {

using Clock = ConnectionStream::Clock;
constexpr std::chrono::milliseconds kPollSlice{100};  // how soon a wait sees the server stop

void AddressOf(const sockaddr_storage& address, std::string& ip, int& port) {
  char text[INET6_ADDRSTRLEN] = {};
  if (address.ss_family == AF_INET) {
    const auto& v4 = reinterpret_cast<const sockaddr_in&>(address);
    inet_ntop(AF_INET, &v4.sin_addr, text, sizeof(text));
    port = ntohs(v4.sin_port);
  } else if (address.ss_family == AF_INET6) {
    const auto& v6 = reinterpret_cast<const sockaddr_in6&>(address);
    inet_ntop(AF_INET6, &v6.sin6_addr, text, sizeof(text));
    port = ntohs(v6.sin6_port);
  }
  ip = text;
  if (ip.rfind("::ffff:", 0) == 0 && ip.find('.') != std::string::npos)
    ip = ip.substr(7);  // IPv4-mapped
}

}  // namespace

ConnectionStream::ConnectionStream(int fd, SSL_CTX* tls, std::chrono::milliseconds write_timeout,
                                   std::function<bool()> stopping)
    : fd_(fd), write_timeout_(write_timeout), stopping_(std::move(stopping)) {
  fcntl(fd_, F_SETFL, fcntl(fd_, F_GETFL, 0) | O_NONBLOCK);
  if (tls != nullptr) {
    ssl_ = SSL_new(tls);
    if (ssl_ != nullptr) SSL_set_fd(ssl_, fd_);
  }
}

ConnectionStream::~ConnectionStream() {
  if (ssl_ != nullptr) {
    // One try, never waits: the close_notify is a courtesy. Only after a handshake, and the
    // error queue is emptied after it (OpenSSL's queue is per thread and SSL_get_error reads
    // it, so what is left would confuse the thread's next connection).
    if (SSL_is_init_finished(ssl_)) SSL_shutdown(ssl_);
    ERR_clear_error();
    SSL_free(ssl_);
  }
  ::shutdown(fd_, SHUT_RDWR);
  ::close(fd_);
}

bool ConnectionStream::Wait(short events, Clock::time_point until) const {
  while (true) {
    if (stopping_()) return false;
    const Clock::time_point now = Clock::now();
    if (now >= until) return false;
    const auto slice = std::min<Clock::duration>(kPollSlice, until - now);
    pollfd descriptor{fd_, events, 0};
    const int timeout_ms = static_cast<int>(
        std::max<int64_t>(1, std::chrono::duration_cast<std::chrono::milliseconds>(slice).count()));
    const int ready = ::poll(&descriptor, 1, timeout_ms);
    if (ready > 0) return true;  // readable, writable, or an error / hang-up the next call reports
    if (ready < 0 && errno != EINTR) return false;
  }
}

template <typename Call>
int ConnectionStream::RetrySsl(Call call, Clock::time_point until) {
  while (true) {
    ERR_clear_error();  // SSL_get_error is reliable only with an empty queue before the call
    const int result = call();
    if (result > 0) return result;
    const int error = SSL_get_error(ssl_, result);
    if (error == SSL_ERROR_WANT_READ) {
      if (!Wait(POLLIN, until)) return -1;
    } else if (error == SSL_ERROR_WANT_WRITE) {
      if (!Wait(POLLOUT, until)) return -1;
    } else {
      return error == SSL_ERROR_ZERO_RETURN ? 0 : -1;
    }
  }
}

bool ConnectionStream::Handshake(Clock::time_point deadline) {
  if (ssl_ == nullptr) return true;
  return RetrySsl([this] { return SSL_accept(ssl_); }, deadline) > 0;
}

bool ConnectionStream::WaitForRequest(std::chrono::milliseconds timeout) {
  if (buffer_begin_ < buffer_end_ || (ssl_ != nullptr && SSL_pending(ssl_) > 0)) return true;
  return Wait(POLLIN, Clock::now() + timeout);
}

bool ConnectionStream::is_readable() const {
  if (buffer_begin_ < buffer_end_ || (ssl_ != nullptr && SSL_pending(ssl_) > 0)) return true;
  return Wait(POLLIN, read_deadline_);
}

bool ConnectionStream::is_writable() const { return Wait(POLLOUT, Clock::now() + write_timeout_); }

ssize_t ConnectionStream::Fill() {
  buffer_begin_ = buffer_end_ = 0;
  ssize_t received = 0;
  if (ssl_ != nullptr) {
    received = RetrySsl(
        [this] { return SSL_read(ssl_, buffer_.data(), static_cast<int>(buffer_.size())); },
        read_deadline_);
  } else {
    while (true) {
      received = ::recv(fd_, buffer_.data(), buffer_.size(), 0);
      if (received >= 0) break;
      if (errno == EINTR) continue;
      if ((errno != EAGAIN && errno != EWOULDBLOCK) || !Wait(POLLIN, read_deadline_)) {
        received = -1;
        break;
      }
    }
  }
  if (received > 0) buffer_end_ = static_cast<size_t>(received);
  if (received < 0 && Clock::now() >= read_deadline_) read_timed_out_ = true;
  return received;
}

ssize_t ConnectionStream::read(char* ptr, size_t size) {
  if (buffer_begin_ == buffer_end_) {
    const ssize_t filled = Fill();
    if (filled <= 0) return filled;
  }
  const size_t n = std::min(size, buffer_end_ - buffer_begin_);
  std::memcpy(ptr, buffer_.data() + buffer_begin_, n);
  buffer_begin_ += n;
  return static_cast<ssize_t>(n);
}

ssize_t ConnectionStream::write(const char* ptr, size_t size) {
  if (size == 0) return 0;
  const Clock::time_point until = Clock::now() + write_timeout_;
  if (ssl_ != nullptr) {
    return RetrySsl(
        [&] { return SSL_write(ssl_, ptr, static_cast<int>(std::min<size_t>(size, 1 << 30))); },
        until);
  }
  while (true) {
    const ssize_t sent = ::send(fd_, ptr, size, MSG_NOSIGNAL);
    if (sent >= 0) return sent;
    if (errno == EINTR) continue;
    if ((errno != EAGAIN && errno != EWOULDBLOCK) || !Wait(POLLOUT, until)) return -1;
  }
}

void ConnectionStream::get_remote_ip_and_port(std::string& ip, int& port) const {
  sockaddr_storage address{};
  socklen_t length = sizeof(address);
  port = 0;
  ip.clear();
  if (::getpeername(fd_, reinterpret_cast<sockaddr*>(&address), &length) == 0)
    AddressOf(address, ip, port);
}

void ConnectionStream::get_local_ip_and_port(std::string& ip, int& port) const {
  sockaddr_storage address{};
  socklen_t length = sizeof(address);
  port = 0;
  ip.clear();
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &length) == 0)
    AddressOf(address, ip, port);
}

}  // namespace uavrecon::server::http
