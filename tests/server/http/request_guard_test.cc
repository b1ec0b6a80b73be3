// CheckRequest (server/http/request_guard.h): the checks that keep web pages from driving a
// local server. Issue 22 found a text/plain POST creating missions and a DELETE with
// `Host: rebind.evil.example` deleting one.
#include "server/http/request_guard.h"

#include <gtest/gtest.h>

namespace uavrecon::server::http {
namespace {

RequestGuardOptions Loopback() { return {"127.0.0.1", {}}; }

int StatusOf(const std::optional<Refusal>& refusal) { return refusal.has_value() ? refusal->http_status : 0; }

TEST(RequestGuardTest, LoopbackServerAnswersOnlyToItsOwnNames) {
  for (const char* host : {"127.0.0.1:8080", "localhost:8080", "LOCALHOST", "[::1]:8080"}) {
    EXPECT_EQ(StatusOf(CheckRequest("GET", host, "", "", Loopback())), 0) << host;
  }
  for (const char* host : {"rebind.evil.example", "rebind.evil.example:8080", "127.0.0.2:8080", ""}) {
    EXPECT_EQ(StatusOf(CheckRequest("DELETE", host, "", "", Loopback())), 403) << host;
    EXPECT_EQ(StatusOf(CheckRequest("GET", host, "", "", Loopback())), 403) << host;
  }
  RequestGuardOptions named = Loopback();
  named.allowed_hosts = {"recon.lab.example"};
  EXPECT_EQ(StatusOf(CheckRequest("GET", "recon.lab.example:8080", "", "", named)), 0);
}

TEST(RequestGuardTest, WildcardBindAcceptsAnyHostUntilNamesAreGiven) {
  EXPECT_EQ(StatusOf(CheckRequest("GET", "10.1.2.3:8080", "", "", {"0.0.0.0", {}})), 0);
  EXPECT_EQ(StatusOf(CheckRequest("GET", "10.1.2.3:8080", "", "", {"0.0.0.0", {"recon.lab.example"}})), 403);
  EXPECT_EQ(StatusOf(CheckRequest("GET", "anything", "", "", {"127.0.0.1", {"*"}})), 0);
  EXPECT_EQ(StatusOf(CheckRequest("GET", "10.0.0.5:80", "", "", {"10.0.0.5", {}})), 0);  // the bound address
}

TEST(RequestGuardTest, PostNeedsJsonContentType) {
  const char* host = "127.0.0.1:8080";
  EXPECT_EQ(StatusOf(CheckRequest("POST", host, "", "application/json", Loopback())), 0);
  EXPECT_EQ(StatusOf(CheckRequest("POST", host, "", "Application/JSON; charset=utf-8", Loopback())), 0);
  for (const char* type : {"text/plain", "text/plain;charset=UTF-8", "application/x-www-form-urlencoded",
                           "multipart/form-data; boundary=x", ""}) {
    EXPECT_EQ(StatusOf(CheckRequest("POST", host, "", type, Loopback())), 415) << type;
  }
  // DELETE needs a CORS preflight cross-site anyway; the Host and Origin checks cover it.
  EXPECT_EQ(StatusOf(CheckRequest("DELETE", host, "", "", Loopback())), 0);
}

TEST(RequestGuardTest, StateChangesFromAnotherOriginAreRefused) {
  const char* host = "127.0.0.1:8080";
  EXPECT_EQ(StatusOf(CheckRequest("POST", host, "http://127.0.0.1:8080", "application/json", Loopback())), 0);
  for (const char* origin : {"http://evil.example", "http://127.0.0.1:9999", "null", "127.0.0.1:8080"}) {
    EXPECT_EQ(StatusOf(CheckRequest("POST", host, origin, "application/json", Loopback())), 403) << origin;
    EXPECT_EQ(StatusOf(CheckRequest("DELETE", host, origin, "", Loopback())), 403) << origin;
  }
  // Reading is not refused for its Origin (the browser keeps the answer from the other page).
  EXPECT_EQ(StatusOf(CheckRequest("GET", host, "http://evil.example", "", Loopback())), 0);
}

TEST(RequestGuardTest, HealthAndTheViewerArePublicReadsNeedReadAndChangesNeedFull) {
  EXPECT_EQ(AccessNeeded("GET", "/healthz"), std::nullopt);
  EXPECT_EQ(AccessNeeded("GET", "/index.html"), std::nullopt);
  EXPECT_EQ(AccessNeeded("HEAD", "/js/api.js"), std::nullopt);
  EXPECT_EQ(AccessNeeded("GET", "/api/v1/missions"), auth::Access::kRead);
  EXPECT_EQ(AccessNeeded("GET", "/api/v1/missions/a/events"), auth::Access::kRead);
  EXPECT_EQ(AccessNeeded("POST", "/api/v1/compare"), auth::Access::kRead);
  EXPECT_EQ(AccessNeeded("POST", "/api/v1/missions"), auth::Access::kFull);
  EXPECT_EQ(AccessNeeded("POST", "/api/v1/missions/a:cancel"), auth::Access::kFull);
  EXPECT_EQ(AccessNeeded("DELETE", "/api/v1/missions/a"), auth::Access::kFull);
  EXPECT_EQ(AccessNeeded("POST", "/index.html"), auth::Access::kFull)
      << "anything else is a change";
  EXPECT_EQ(AccessNeeded("PUT", "/api/v1/missions/a"), auth::Access::kFull);
}

TEST(RequestGuardTest, OnlyEventStreamsTakeTheTokenFromTheQuery) {
  EXPECT_EQ(CredentialOf("GET", "/api/v1/missions", "Bearer abc", ""), "Bearer abc");
  EXPECT_EQ(CredentialOf("GET", "/api/v1/missions/a/events", "", "abc"), "Bearer abc");
  EXPECT_EQ(CredentialOf("GET", "/api/v1/missions/a/events", "Bearer header", "query"),
            "Bearer header");
  EXPECT_EQ(CredentialOf("GET", "/api/v1/missions", "", "abc"), "");
  EXPECT_EQ(CredentialOf("DELETE", "/api/v1/missions/a/events", "", "abc"), "");
}

}  // namespace
}  // namespace uavrecon::server::http
