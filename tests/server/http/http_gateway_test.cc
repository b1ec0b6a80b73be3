// The HTTP face over a real server on 127.0.0.1 (ephemeral ports) with a real SQLite store:
// every endpoint, the errors, event streams with resume, and the stream cap.
#include "server/http/http_gateway.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <httplib.h>

#include <fstream>
#include <regex>
#include <thread>

#include "absl/strings/str_cat.h"
#include "nlohmann/json.hpp"
#include "storage/artifact_files.h"
#include "tests/server/server_test_support.h"

namespace uavrecon::server::http {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;
using nlohmann::json;

constexpr const char* kShortSpec =
    R"({"camera": {"width_px": 320, "height_px": 240}, "planner": {"strategy": "HELIX"}, "limits": {"max_sim_time_s": 4}})";
constexpr const char* kLongSpec =
    R"({"camera": {"width_px": 320, "height_px": 240}, "planner": {"strategy": "HELIX"}, "limits": {"max_sim_time_s": 600}})";

class HttpGatewayTest : public ::testing::Test {
 protected:
  void SetUp() override { Start(12); }
  void Start(int max_event_streams) {
    dir_ = testing::FreshDir("");
    fs::create_directories(dir_ / "web");
    std::ofstream(dir_ / "web" / "index.html") << "<html><body>uavrecon viewer</body></html>";
    fs::create_directories(dir_ / "web" / "js");
    std::ofstream(dir_ / "web" / "js" / "app.js") << "export const x = 1;";
    std::ofstream(dir_ / "web" / "package.json") << "{}";
    std::ofstream(dir_ / "web" / ".hidden.html") << "x";
    std::ofstream(dir_ / "secret.html") << "x";
    fs::create_directories(dir_ / "web" / "scripts");
    std::ofstream(dir_ / "web" / "scripts" / "build.mjs") << "x";
    fs::create_directories(dir_ / "web" / "node_modules" / "dep");
    std::ofstream(dir_ / "web" / "node_modules" / "dep" / "index.js") << "x";
    ServerOptions options;
    options.data_dir = dir_ / "data";
    options.workers = 1;
    running_ = testing::StartServer(options);
    ASSERT_NE(running_.server, nullptr);
    HttpOptions http;
    http.address = "127.0.0.1:0";
    http.web_dir = dir_ / "web";
    http.threads = max_event_streams + 4;
    http.max_event_streams = max_event_streams;
    http.connections.max_connections_per_client = http.threads - 1;
    auto gateway = HttpGateway::Start(&running_.server->service(), http);
    ASSERT_TRUE(gateway.ok()) << gateway.status();
    gateway_ = std::move(*gateway);
    client_ = std::make_unique<httplib::Client>("127.0.0.1", gateway_->port());
    client_->set_read_timeout(60, 0);
  }
  void TearDown() override {
    if (gateway_) gateway_->Stop();
  }
  std::string Create(const std::string& id, const char* spec = kShortSpec) {
    auto res = client_->Post(absl::StrCat("/api/v1/missions?mission_id=", id, "&label=sweep%3Dh1").c_str(), spec,
                             "application/json");
    EXPECT_TRUE(res) << "no response";
    if (!res) return "";
    EXPECT_EQ(res->status, 200) << res->body;
    return json::parse(res->body)["name"];
  }
  json GetJson(const std::string& path, int expected_status = 200) {
    auto res = client_->Get(path.c_str());
    EXPECT_TRUE(res);
    if (!res) return {};
    EXPECT_EQ(res->status, expected_status) << path << ": " << res->body;
    return json::parse(res->body, nullptr, false);
  }
  // The SSE body until the server ends the stream, split into (id, data) records.
  std::vector<std::pair<int64_t, json>> Events(const std::string& id, const std::string& last_event_id = "") {
    httplib::Headers headers;
    if (!last_event_id.empty()) headers.emplace("Last-Event-ID", last_event_id);
    auto res = client_->Get(absl::StrCat("/api/v1/missions/", id, "/events").c_str(), headers);
    EXPECT_TRUE(res);
    std::vector<std::pair<int64_t, json>> events;
    if (!res) return events;
    EXPECT_EQ(res->status, 200) << res->body;
    EXPECT_THAT(res->get_header_value("Content-Type"), HasSubstr("text/event-stream"));
    const std::regex record(R"(id: (\d+)\ndata: ([^\n]*)\n\n)");
    for (std::sregex_iterator it(res->body.begin(), res->body.end(), record), end; it != end; ++it) {
      events.emplace_back(std::stoll((*it)[1]), json::parse((*it)[2].str()));
    }
    return events;
  }

  fs::path dir_;
  testing::RunningServer running_;
  std::unique_ptr<HttpGateway> gateway_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(HttpGatewayTest, HealthAndTheViewerFiles) {
  auto health = client_->Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  EXPECT_EQ(health->body, "ok");
  auto index = client_->Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_THAT(index->body, HasSubstr("uavrecon viewer"));
  EXPECT_EQ(index->get_header_value("Content-Type"), "text/html; charset=utf-8");
  auto script = client_->Get("/js/app.js");
  ASSERT_TRUE(script);
  EXPECT_EQ(script->status, 200);
  EXPECT_EQ(script->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  // Issue 22: the static server also served package.json and node_modules/, and "%00"
  // truncated a name (index.html served as JavaScript). Only the viewer's files are served.
  for (const char* path : {"/package.json", "/node_modules/dep/index.js", "/scripts/build.mjs", "/index.html%00.js",
                           "/js/../package.json", "/%2e%2e/secret.html", "/.hidden.html", "/js/app.js%00"}) {
    auto res = client_->Get(path);
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 404) << path << " -> " << res->body.substr(0, 80);
  }
  EXPECT_EQ(GetJson("/api/v1/unknown", 404)["code"], "NOT_FOUND");
}

TEST_F(HttpGatewayTest, CreateWatchFetchCompareAndDelete) {
  const std::string name = Create("web-one");
  EXPECT_EQ(name, "missions/web-one");
  const json mission = GetJson("/api/v1/missions/web-one");
  EXPECT_EQ(mission["spec"]["camera"]["width_px"], 320);  // the body's fields over the defaults
  EXPECT_EQ(mission["labels"]["sweep"], "h1");

  // The stream follows the mission live to its end, in order, ending with the completion.
  const auto events = Events("web-one");
  ASSERT_GE(events.size(), 4u);
  for (size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(events[i].first, static_cast<int64_t>(i + 1));
    EXPECT_EQ(events[i].second["sequence"], std::to_string(i + 1));
  }
  EXPECT_TRUE(events.back().second.contains("completion"));
  EXPECT_EQ(events.back().second["completion"]["state"], "SUCCEEDED");
  // A reconnect with Last-Event-ID gets only what came after, no duplicates.
  const auto resumed = Events("web-one", std::to_string(events.size() - 2));
  ASSERT_EQ(resumed.size(), 2u);
  EXPECT_EQ(resumed.front().first, static_cast<int64_t>(events.size() - 1));

  auto cloud = client_->Get("/api/v1/missions/web-one/cloud.ply");
  ASSERT_TRUE(cloud);
  EXPECT_EQ(cloud->status, 200);
  EXPECT_EQ(cloud->body.substr(0, 4), "ply\n");
  EXPECT_EQ(cloud->get_header_value("X-Content-SHA256"), storage::Sha256Hex(cloud->body));
  auto live = client_->Get("/api/v1/missions/web-one/live_cloud.ply");
  ASSERT_TRUE(live);
  EXPECT_EQ(live->body, cloud->body);  // ended: the live cloud is the stored one
  auto metrics = client_->Get("/api/v1/missions/web-one/artifacts/metrics.csv");
  ASSERT_TRUE(metrics);
  EXPECT_EQ(metrics->status, 200);
  EXPECT_THAT(metrics->body, HasSubstr("sim_time_s,map_points"));
  EXPECT_EQ(GetJson("/api/v1/missions/web-one/artifacts/passwd", 404)["code"], "NOT_FOUND");

  auto compare = client_->Post("/api/v1/compare?name=missions/web-one&reference_name=missions/web-one", "", "application/json");
  ASSERT_TRUE(compare);
  EXPECT_EQ(compare->status, 200) << compare->body;
  EXPECT_GT(json::parse(compare->body)["icp_fitness"].get<double>(), 0.999);

  const json list = GetJson("/api/v1/missions?filter=labels.sweep%3Dh1");
  ASSERT_EQ(list["missions"].size(), 1u);
  auto removed = client_->Delete("/api/v1/missions/web-one");
  ASSERT_TRUE(removed);
  EXPECT_EQ(removed->status, 200);
  EXPECT_EQ(GetJson("/api/v1/missions/web-one", 404)["code"], "NOT_FOUND");
}

TEST_F(HttpGatewayTest, PagingCancelAndTheLiveCloud) {
  Create("long-one", kLongSpec);
  for (int i = 0; i < 4; ++i) Create(absl::StrCat("queued-", i), kLongSpec);
  const json first = GetJson("/api/v1/missions?page_size=2");
  ASSERT_EQ(first["missions"].size(), 2u);
  EXPECT_EQ(first["missions"][0]["name"], "missions/queued-3");
  const std::string token = first["next_page_token"];
  const json second = GetJson(absl::StrCat("/api/v1/missions?page_size=2&page_token=", token));
  EXPECT_EQ(second["missions"][0]["name"], "missions/queued-1");

  // The running mission's map grows on the live endpoint.
  std::string live;
  for (int i = 0; i < 300 && live.size() < 2000; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    auto res = client_->Get("/api/v1/missions/long-one/live_cloud.ply");
    ASSERT_TRUE(res);
    live = res->body;
  }
  EXPECT_GT(live.size(), 2000u);
  auto busy = client_->Delete("/api/v1/missions/long-one");
  ASSERT_TRUE(busy);
  EXPECT_EQ(busy->status, 409);
  for (const char* id : {"long-one", "queued-0", "queued-1", "queued-2", "queued-3"}) {
    auto res = client_->Post(absl::StrCat("/api/v1/missions/", id, ":cancel").c_str(), "", "application/json");
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200) << res->body;
  }
  const auto events = Events("long-one");
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().second["completion"]["state"], "CANCELLED");
}

TEST_F(HttpGatewayTest, BadInputGetsJsonErrorsWithTheRightStatus) {
  auto bad_json = client_->Post("/api/v1/missions", "{not json", "application/json");
  ASSERT_TRUE(bad_json);
  EXPECT_EQ(bad_json->status, 400);
  EXPECT_EQ(json::parse(bad_json->body)["code"], "INVALID_ARGUMENT");
  auto unknown_field = client_->Post("/api/v1/missions", R"({"planner": {"voxel_size": 1}})", "application/json");
  ASSERT_TRUE(unknown_field);
  EXPECT_EQ(unknown_field->status, 400);
  EXPECT_THAT(unknown_field->body, HasSubstr("voxel_size"));
  auto invalid = client_->Post("/api/v1/missions", R"({"planner": {"voxel_resolution_m": -1}})", "application/json");
  ASSERT_TRUE(invalid);
  EXPECT_EQ(invalid->status, 400);
  EXPECT_THAT(invalid->body, HasSubstr("planner.voxel_resolution_m"));
  EXPECT_EQ(GetJson("/api/v1/missions/nope", 404)["code"], "NOT_FOUND");
  EXPECT_EQ(GetJson("/api/v1/missions/Bad_Id", 400)["code"], "INVALID_ARGUMENT");
  EXPECT_EQ(GetJson("/api/v1/missions?page_token=garbage", 400)["code"], "INVALID_ARGUMENT");
  EXPECT_EQ(GetJson("/api/v1/missions?page_size=abc", 400)["code"], "INVALID_ARGUMENT");
  EXPECT_EQ(GetJson("/api/v1/missions?page_size=-3", 400)["code"], "INVALID_ARGUMENT");
  EXPECT_EQ(GetJson("/api/v1/missions/nope/events", 404)["code"], "NOT_FOUND");
  EXPECT_EQ(GetJson("/api/v1/nothing-here", 404)["code"], "NOT_FOUND");
  Create("dup");
  auto duplicate = client_->Post("/api/v1/missions?mission_id=dup", kShortSpec, "application/json");
  ASSERT_TRUE(duplicate);
  EXPECT_EQ(duplicate->status, 409);
  httplib::Headers bad_resume = {{"Last-Event-ID", "yesterday"}};
  auto resume = client_->Get("/api/v1/missions/dup/events", bad_resume);
  ASSERT_TRUE(resume);
  EXPECT_EQ(resume->status, 400);

  auto wrong_method = client_->Get("/api/v1/missions/dup:cancel");
  ASSERT_TRUE(wrong_method);
  EXPECT_EQ(wrong_method->status, 405);
  EXPECT_EQ(wrong_method->get_header_value("Allow"), "POST");
  auto delete_collection = client_->Delete("/api/v1/missions");
  ASSERT_TRUE(delete_collection);
  EXPECT_EQ(delete_collection->status, 405);
  auto get_compare = client_->Get("/api/v1/compare");
  ASSERT_TRUE(get_compare);
  EXPECT_EQ(get_compare->status, 405);
  // Still serving.
  auto health = client_->Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

// Issue 22, found from outside: a 200 KB body of nested arrays crashed the server (stack
// overflow), and invalid UTF-8 in a string got 500 (the error reply itself could not be
// printed). Both are the client's mistakes: 400, and the server still answers.
TEST_F(HttpGatewayTest, HostileBodiesGet400AndTheServerSurvives) {
  const std::string nested = "{\"display_name\":" + std::string(100000, '[') + std::string(100000, ']') + "}";
  auto deep = client_->Post("/api/v1/missions", nested, "application/json");
  ASSERT_TRUE(deep) << "the server did not answer";
  EXPECT_EQ(deep->status, 400);
  EXPECT_THAT(deep->body, HasSubstr("deeper than 64 levels"));
  auto bad_utf8 = client_->Post("/api/v1/missions", "{\"display_name\": \"caf\xC3\x28\"}", "application/json");
  ASSERT_TRUE(bad_utf8);
  EXPECT_EQ(bad_utf8->status, 400);
  EXPECT_EQ(json::parse(bad_utf8->body)["code"], "INVALID_ARGUMENT");
  auto duplicate_key = client_->Post("/api/v1/missions", R"({"seed": 1, "seed": 2})", "application/json");
  ASSERT_TRUE(duplicate_key);
  EXPECT_EQ(duplicate_key->status, 400);
  EXPECT_THAT(duplicate_key->body, HasSubstr("'seed' twice"));
  // A body over the limit (4 MiB) is refused as a whole, not buffered and parsed.
  auto huge = client_->Post("/api/v1/missions", std::string(5 << 20, ' '), "application/json");
  ASSERT_TRUE(huge);
  EXPECT_EQ(huge->status, 413);
  auto health = client_->Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

// Issue 22: any web page could drive the server: a text/plain POST (sent cross-site without a
// preflight) created a mission, and a DELETE under a rebound DNS name deleted one.
TEST_F(HttpGatewayTest, WebPagesOfOtherSitesCannotChangeState) {
  auto plain = client_->Post("/api/v1/missions?mission_id=from-a-form", kShortSpec, "text/plain");
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->status, 415);
  EXPECT_EQ(GetJson("/api/v1/missions/from-a-form", 404)["code"], "NOT_FOUND");
  Create("kept");
  httplib::Headers rebound = {{"Host", "rebind.evil.example"}};
  auto rebind = client_->Delete("/api/v1/missions/kept", rebound);
  ASSERT_TRUE(rebind);
  EXPECT_EQ(rebind->status, 403);
  httplib::Headers other_site = {{"Origin", "http://evil.example"}};
  auto cross = client_->Post("/api/v1/missions/kept:cancel", other_site, "{}", "application/json");
  ASSERT_TRUE(cross);
  EXPECT_EQ(cross->status, 403);
  EXPECT_EQ(GetJson("/api/v1/missions/kept", 200)["name"], "missions/kept");
}

class HttpGatewayStreamCapTest : public HttpGatewayTest {
 protected:
  void SetUp() override { Start(1); }
};

TEST_F(HttpGatewayStreamCapTest, StreamsPastTheCapGet503AndTheApiStillAnswers) {
  Create("held", kLongSpec);
  std::atomic<bool> first_open{false};
  std::thread holder([&] {
    httplib::Client client("127.0.0.1", gateway_->port());
    client.set_read_timeout(120, 0);
    client.Get("/api/v1/missions/held/events", [&](const char*, size_t) {
      first_open = true;
      return true;
    });
  });
  while (!first_open) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  auto second = client_->Get("/api/v1/missions/held/events");
  ASSERT_TRUE(second);
  EXPECT_EQ(second->status, 503);
  EXPECT_THAT(second->body, HasSubstr("too many open event streams"));
  EXPECT_EQ(GetJson("/api/v1/missions/held")["name"], "missions/held");
  auto cancel = client_->Post("/api/v1/missions/held:cancel", "", "application/json");
  ASSERT_TRUE(cancel);
  holder.join();  // the held stream ends with the mission
}

}  // namespace
}  // namespace uavrecon::server::http
