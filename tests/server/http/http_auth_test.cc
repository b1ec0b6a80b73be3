// Bearer tokens on the HTTP face (issue 22, finding 9: bound to 0.0.0.0, anyone who reached
// the port could read, create, cancel and delete missions). A server on 127.0.0.1 with a
// `read` and a `full` token.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "absl/strings/str_cat.h"
#include "server/http/http_gateway.h"
#include "tests/server/server_test_support.h"

// After the project's headers: httplib.h includes <resolv.h>, whose `_res` macro breaks
// Eigen's headers when they come later.
#include <httplib.h>  // NOLINT(build/include_order)

namespace uavrecon::server::http {
namespace {
using ::testing::HasSubstr;

constexpr const char* kReadToken = "read-token-0123456789";
constexpr const char* kFullToken = "full-token-0123456789";
constexpr const char* kShortSpec =
    R"({"camera": {"width_px": 320, "height_px": 240}, "planner": {"strategy": "HELIX"}, "limits": {"max_sim_time_s": 600}})";

std::shared_ptr<const auth::TokenTable> Tokens() {
  auto table =
      auth::TokenTable::Parse(absl::StrCat(kReadToken, " read\n", kFullToken, " full\n"), "test");
  EXPECT_TRUE(table.ok()) << table.status();
  return std::make_shared<const auth::TokenTable>(*std::move(table));
}

httplib::Headers Bearer(const char* token) {
  return {{"Authorization", absl::StrCat("Bearer ", token)}};
}

class HttpAuthTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::filesystem::path dir = testing::FreshDir("");
    std::filesystem::create_directories(dir / "web");
    std::ofstream(dir / "web" / "index.html") << "<html>viewer</html>";
    ServerOptions options;
    options.data_dir = dir / "data";
    options.workers = 1;
    running_ = testing::StartServer(options);
    ASSERT_NE(running_.server, nullptr);
    HttpOptions http;
    http.address = "127.0.0.1:0";
    http.web_dir = dir / "web";
    http.tokens = Tokens();
    auto gateway = HttpGateway::Start(&running_.server->service(), http);
    ASSERT_TRUE(gateway.ok()) << gateway.status();
    gateway_ = std::move(*gateway);
    client_ = std::make_unique<httplib::Client>("127.0.0.1", gateway_->port());
  }
  void TearDown() override {
    if (gateway_) gateway_->Stop();
  }
  int Status(const httplib::Result& res) { return res ? res->status : -1; }

  testing::RunningServer running_;
  std::unique_ptr<HttpGateway> gateway_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(HttpAuthTest, HealthAndTheViewerNeedNoToken) {
  EXPECT_EQ(Status(client_->Get("/healthz")), 200);
  EXPECT_EQ(Status(client_->Get("/")), 200) << "the viewer loads and asks for a token";
}

TEST_F(HttpAuthTest, TheApiAnswers401WithoutAKnownToken) {
  for (const httplib::Headers& headers : {httplib::Headers{}, Bearer("unknown-token-0123456789"),
                                          httplib::Headers{{"Authorization", "Basic eDp5"}}}) {
    auto res = client_->Get("/api/v1/missions", headers);
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 401) << res->body;
    EXPECT_EQ(res->get_header_value("WWW-Authenticate"), R"(Bearer realm="uavrecon")");
    EXPECT_THAT(res->body, HasSubstr("UNAUTHENTICATED"));
  }
  EXPECT_EQ(Status(client_->Post("/api/v1/missions", kShortSpec, "application/json")), 401);
  EXPECT_EQ(Status(client_->Delete("/api/v1/missions/x")), 401);
  EXPECT_EQ(Status(client_->Get("/api/v1/missions/x/events")), 401);
}

TEST_F(HttpAuthTest, AReadTokenReadsButChangesNothing) {
  EXPECT_EQ(Status(client_->Get("/api/v1/missions", Bearer(kReadToken))), 200);
  auto created = client_->Post("/api/v1/missions?mission_id=m1", Bearer(kFullToken), kShortSpec,
                               "application/json");
  ASSERT_TRUE(created);
  ASSERT_EQ(created->status, 200) << created->body;
  EXPECT_EQ(Status(client_->Get("/api/v1/missions/m1", Bearer(kReadToken))), 200);
  auto refused =
      client_->Post("/api/v1/missions", Bearer(kReadToken), kShortSpec, "application/json");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 403);
  EXPECT_THAT(refused->body, HasSubstr("PERMISSION_DENIED"));
  EXPECT_EQ(Status(client_->Post("/api/v1/missions/m1:cancel", Bearer(kReadToken), "{}",
                                 "application/json")),
            403);
  EXPECT_EQ(Status(client_->Delete("/api/v1/missions/m1", Bearer(kReadToken))), 403);
  // Compare only reads: a read token gets past authorisation (to a 400/404 for these names).
  const int compared =
      Status(client_->Post("/api/v1/compare?name=missions/m1&reference_name=missions/none",
                           Bearer(kReadToken), "{}", "application/json"));
  EXPECT_NE(compared, 401);
  EXPECT_NE(compared, 403);
  EXPECT_EQ(Status(client_->Post("/api/v1/missions/m1:cancel", Bearer(kFullToken), "{}",
                                 "application/json")),
            200);
}

TEST_F(HttpAuthTest, EventStreamsTakeTheTokenFromTheQueryForEventSource) {
  EXPECT_EQ(
      Status(client_->Get("/api/v1/missions/none/events?access_token=unknown-token-0123456789")),
      401);
  EXPECT_EQ(Status(client_->Get(
                absl::StrCat("/api/v1/missions/none/events?access_token=", kReadToken).c_str())),
            404)
      << "past authorisation: the mission does not exist";
  EXPECT_EQ(
      Status(client_->Get(absl::StrCat("/api/v1/missions?access_token=", kReadToken).c_str())), 401)
      << "only event streams take a token from the query";
}

TEST(HttpExposureTest, AnAddressOtherMachinesReachNeedsTokensOrInsecure) {
  HttpOptions options;
  options.address = "0.0.0.0:8080";
  const absl::Status refused = ValidateHttpOptions(options);
  EXPECT_EQ(refused.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(refused.message(),
              HasSubstr("http address '0.0.0.0:8080' is reachable from other machines"));
  EXPECT_THAT(refused.message(), HasSubstr("--auth-tokens"));
  options.insecure = true;
  EXPECT_TRUE(ValidateHttpOptions(options).ok());
  options.insecure = false;
  options.tokens = Tokens();
  EXPECT_TRUE(ValidateHttpOptions(options).ok());
  for (const char* loopback :
       {"127.0.0.1:8080", "localhost:8080", "[::1]:8080", "127.0.0.5:8080"}) {
    options.tokens = nullptr;
    options.address = loopback;
    EXPECT_TRUE(ValidateHttpOptions(options).ok()) << loopback;
  }
}

TEST(HttpExposureTest, OneClientMayNotHoldEveryThread) {
  HttpOptions options;
  options.threads = 8;
  options.max_event_streams = 4;
  options.connections.max_connections_per_client = 8;
  EXPECT_THAT(ValidateHttpOptions(options).message(),
              HasSubstr("http max_connections_per_client must be in [1, threads = 8)"));
  options.connections.max_connections_per_client = 4;
  options.connections.request_read_deadline = std::chrono::milliseconds(10);
  EXPECT_THAT(ValidateHttpOptions(options).message(),
              HasSubstr("http request_read_deadline must be >= 100 ms"));
}

}  // namespace
}  // namespace uavrecon::server::http
