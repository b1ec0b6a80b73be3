// The HTTP face under slow and idle clients, and over TLS (server/http/guarded_server.h).
// Issue 22, finding 5: 16 connections that each sent a header line every 3 s kept /healthz
// timing out for as long as they lasted; 40 idle sockets delayed it by 7 s. Raw sockets on
// loopback; the client that must still be answered connects from 127.0.0.2 (another address
// of the loopback interface), the slow ones from 127.0.0.1.
#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include "absl/strings/match.h"
#include "server/http/http_gateway.h"
#include "tests/server/server_test_support.h"

// After the project's headers: httplib.h includes <resolv.h>, whose `_res` macro breaks
// Eigen's headers when they come later.
#include <httplib.h>  // NOLINT(build/include_order)

namespace uavrecon::server::http {
namespace {
using ::testing::StartsWith;

const std::filesystem::path kTlsData = UAVRECON_TLS_TESTDATA;

// A TCP connection from `source` to 127.0.0.1:`port`; -1 when it cannot connect.
int ConnectFrom(const char* source, int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in local{};
  local.sin_family = AF_INET;
  inet_pton(AF_INET, source, &local.sin_addr);
  sockaddr_in remote{};
  remote.sin_family = AF_INET;
  remote.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, "127.0.0.1", &remote.sin_addr);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&local), sizeof(local)) != 0 ||
      ::connect(fd, reinterpret_cast<sockaddr*>(&remote), sizeof(remote)) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

void Send(int fd, const std::string& bytes) {
  ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
}

// What arrives on `fd` until the peer closes it or `timeout_ms` passes without data.
std::string ReadUntilClosed(int fd, int timeout_ms) {
  std::string received;
  char buffer[4096];
  pollfd descriptor{fd, POLLIN, 0};
  while (::poll(&descriptor, 1, timeout_ms) > 0) {
    const ssize_t n = ::recv(fd, buffer, sizeof(buffer), 0);
    if (n <= 0) break;
    received.append(buffer, static_cast<size_t>(n));
  }
  return received;
}

bool HasData(int fd) {
  pollfd descriptor{fd, POLLIN, 0};
  return ::poll(&descriptor, 1, 0) > 0;
}

// The length of the complete "200 OK" replies (head and Content-Length body) at the start of
// `received`, and their count; a reply whose body has not all arrived yet is not counted.
struct ReplyScan {
  size_t count = 0;
  size_t bytes = 0;
};
ReplyScan ScanReplies(const std::string& received) {
  ReplyScan scan;
  while (absl::StartsWith(received.substr(scan.bytes), "HTTP/1.1 200 OK")) {
    const size_t head_end = received.find("\r\n\r\n", scan.bytes);
    if (head_end == std::string::npos) break;
    const size_t length_at = received.find("Content-Length: ", scan.bytes);
    if (length_at == std::string::npos || length_at > head_end) break;
    const size_t body_bytes = std::stoul(received.substr(length_at + 16));
    const size_t end = head_end + 4 + body_bytes;
    if (end > received.size()) break;
    scan.bytes = end;
    ++scan.count;
  }
  return scan;
}
size_t CompleteReplies(const std::string& received) { return ScanReplies(received).count; }
size_t ReplyBytes(const std::string& received) { return ScanReplies(received).bytes; }

class GuardedServerTest : public ::testing::Test {
 protected:
  void Start(ConnectionLimits limits, auth::TlsFiles tls = {}) {
    ServerOptions options;
    options.data_dir = testing::FreshDir("") / "data";
    options.workers = 1;
    running_ = testing::StartServer(options);
    ASSERT_NE(running_.server, nullptr);
    HttpOptions http;
    http.address = "127.0.0.1:0";
    http.threads = 10;
    http.max_event_streams = 2;
    http.connections = limits;
    http.tls = tls;
    auto gateway = HttpGateway::Start(&running_.server->service(), http);
    ASSERT_TRUE(gateway.ok()) << gateway.status();
    gateway_ = std::move(*gateway);
  }
  void TearDown() override {
    for (int fd : sockets_) ::close(fd);
    if (gateway_) gateway_->Stop();
  }
  int Open(const char* source) {
    const int fd = ConnectFrom(source, gateway_->port());
    EXPECT_GE(fd, 0) << "cannot connect from " << source;
    if (fd >= 0) sockets_.push_back(fd);
    return fd;
  }
  std::string Healthz(const char* source) {
    const int fd = Open(source);
    Send(fd, "GET /healthz HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n");
    return ReadUntilClosed(fd, 60'000);
  }

  testing::RunningServer running_;
  std::unique_ptr<HttpGateway> gateway_;
  std::vector<int> sockets_;
};

TEST_F(GuardedServerTest, SlowClientsOfOneAddressCannotTakeTheApi) {
  ConnectionLimits limits;
  limits.max_connections_per_client = 4;
  limits.request_read_deadline = std::chrono::minutes(5);  // only the cap at work here
  Start(limits);
  // More requests that never finish than the pool has threads (10), all from one address.
  std::vector<int> slow;
  for (int i = 0; i < 16; ++i) {
    slow.push_back(Open("127.0.0.1"));
    Send(slow.back(), "GET /healthz HTTP/1.1\r\nX-Slow: 1\r\n");
  }
  int refused = 0;
  for (int fd : slow) {
    const std::string reply = ReadUntilClosed(fd, 2'000);
    if (!reply.empty()) {
      EXPECT_THAT(reply, StartsWith("HTTP/1.1 429 Too Many Requests"));
      EXPECT_THAT(reply, ::testing::HasSubstr("RESOURCE_EXHAUSTED"));
      ++refused;
    }
  }
  EXPECT_EQ(refused, 12) << "the cap admits 4 connections of 127.0.0.1";
  EXPECT_THAT(Healthz("127.0.0.2"), StartsWith("HTTP/1.1 200 OK"));
  int still_held = 0;
  for (int fd : slow)
    still_held += !HasData(fd) && ::send(fd, "X-More: 1\r\n", 11, MSG_NOSIGNAL) > 0;
  EXPECT_EQ(still_held, 4)
      << "the admitted slow requests were still open while /healthz was answered";
}

TEST_F(GuardedServerTest, ARequestThatTricklesInIsCutAtTheDeadline) {
  ConnectionLimits limits;
  limits.request_read_deadline = std::chrono::milliseconds(1'000);
  Start(limits);
  const int fd = Open("127.0.0.1");
  Send(fd, "GET /healthz HTTP/1.1\r\n");
  // A header line every 200 ms (well inside any per-read timeout) for up to 60 s, until the
  // server answers or closes.
  std::string reply;
  for (int i = 0; i < 300 && reply.empty(); ++i) {
    Send(fd, "X-Slow: 1\r\n");
    pollfd descriptor{fd, POLLIN, 0};
    if (::poll(&descriptor, 1, 200) > 0) reply = ReadUntilClosed(fd, 10'000);
  }
  EXPECT_THAT(reply, StartsWith("HTTP/1.1 400"))
      << "cut at the deadline, not served whenever it ends";
  EXPECT_THAT(Healthz("127.0.0.1"), StartsWith("HTTP/1.1 200 OK"));
}

TEST_F(GuardedServerTest, AConnectionThatSendsNothingIsClosed) {
  ConnectionLimits limits;
  limits.request_read_deadline = std::chrono::milliseconds(500);
  Start(limits);
  const int fd = Open("127.0.0.1");
  pollfd descriptor{fd, POLLIN, 0};
  ASSERT_GT(::poll(&descriptor, 1, 60'000), 0) << "never closed";
  char byte = 0;
  EXPECT_EQ(::recv(fd, &byte, 1, 0), 0) << "closed without a reply";
}

// Our loop, not cpp-httplib's, serves keep-alive: several requests on one socket get one
// reply each (an HTTP client library would hide a broken loop by reconnecting).
TEST_F(GuardedServerTest, KeptAliveConnectionsServeSeveralRequests) {
  Start(ConnectionLimits{});
  const int fd = Open("127.0.0.1");
  const std::string request = "GET /healthz HTTP/1.1\r\nHost: localhost\r\n\r\n";
  Send(fd, request + request + request);
  std::string replies;
  char buffer[4096];
  pollfd descriptor{fd, POLLIN, 0};
  while (CompleteReplies(replies) < 3 && ::poll(&descriptor, 1, 60'000) > 0) {
    const ssize_t n = ::recv(fd, buffer, sizeof(buffer), 0);
    if (n <= 0) break;
    replies.append(buffer, static_cast<size_t>(n));
  }
  EXPECT_EQ(CompleteReplies(replies), 3u) << replies;
  EXPECT_EQ(replies.size(), ReplyBytes(replies)) << "nothing after the third reply";
  EXPECT_FALSE(HasData(fd)) << "the connection stays open, idle, after the three replies";
}

TEST_F(GuardedServerTest, HttpsServesTheApiAndPlaintextGetsNothing) {
  Start(ConnectionLimits{}, {kTlsData / "server_cert.pem", kTlsData / "server_key.pem"});
  httplib::Client plain("127.0.0.1", gateway_->port());
  plain.set_read_timeout(20, 0);
  EXPECT_FALSE(plain.Get("/healthz")) << "a plaintext request to the HTTPS port is not served";
  // After failed handshakes, the next ones still work (OpenSSL's error queue is per thread).
  for (int i = 0; i < 3; ++i) {
    httplib::SSLClient tls("localhost", gateway_->port());
    tls.set_ca_cert_path((kTlsData / "server_cert.pem").c_str());
    tls.enable_server_certificate_verification(true);
    auto res = tls.Get("/api/v1/missions");
    ASSERT_TRUE(res) << httplib::to_string(res.error());
    EXPECT_EQ(res->status, 200) << res->body;
    EXPECT_FALSE(plain.Get("/healthz"));
  }
}

}  // namespace
}  // namespace uavrecon::server::http
