// End-to-end tests of ReconService over a real gRPC server on 127.0.0.1 (ephemeral port) with
// a real SQLite store in a temp folder.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <thread>

#include "absl/strings/str_cat.h"
#include "sim/mission/result_files.h"
#include "storage/artifact_files.h"
#include "tests/server/server_test_support.h"

namespace uavrecon::server {
namespace {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;
using testing::Create;
using testing::Deadline;
using testing::ShortSpec;
using testing::WaitForEnd;
using testing::WatchAll;

ServerOptions OptionsIn(const fs::path& dir, int workers = 2) {
  ServerOptions options;
  options.data_dir = dir / "data";
  options.workers = workers;
  return options;
}

TEST(ReconServiceTest, SubmitWatchFetchAndCompareEndToEnd) {
  const fs::path dir = testing::FreshDir("");
  testing::RunningServer running = testing::StartServer(OptionsIn(dir));
  ASSERT_NE(running.stub, nullptr);
  v1::Mission created;
  ASSERT_TRUE(Create(*running.stub, ShortSpec(), &created, "e2e").ok());
  EXPECT_EQ(created.name(), "missions/e2e");
  EXPECT_EQ(created.state(), v1::Mission::PENDING);

  grpc::Status watch_status;
  const std::vector<v1::MissionEvent> events = WatchAll(*running.stub, "missions/e2e", &watch_status);
  ASSERT_TRUE(watch_status.ok()) << watch_status.error_message();
  ASSERT_GE(events.size(), 5u);
  for (size_t i = 0; i < events.size(); ++i) EXPECT_EQ(events[i].sequence(), static_cast<int64_t>(i + 1));
  ASSERT_TRUE(events.back().has_completion());
  EXPECT_EQ(events.back().completion().state(), v1::Mission::SUCCEEDED) << events.back().completion().error();
  int metrics = 0;
  for (const auto& e : events) metrics += e.has_metrics() ? 1 : 0;
  EXPECT_GE(metrics, 3);

  // The completion is published after the artifacts are stored: everything is there now.
  v1::GetMissionRequest get;
  get.set_name("missions/e2e");
  v1::Mission mission;
  ASSERT_TRUE(running.stub->GetMission(Deadline().get(), get, &mission).ok());
  EXPECT_EQ(mission.state(), v1::Mission::SUCCEEDED);
  EXPECT_EQ(mission.attempt_count(), 1);
  EXPECT_GT(mission.summary().map_points(), 100);
  EXPECT_TRUE(mission.has_start_time() && mission.has_end_time());

  testing::Download cloud = testing::Fetch(*running.stub, "missions/e2e", v1::CLOUD_PLY);
  ASSERT_TRUE(cloud.status.ok()) << cloud.status.error_message();
  EXPECT_EQ(cloud.total_size_bytes, static_cast<int64_t>(cloud.bytes.size()));
  EXPECT_EQ(cloud.sha256, storage::Sha256Hex(cloud.bytes));
  auto record = running.server->repository().GetArtifact("e2e", v1::CLOUD_PLY);
  ASSERT_TRUE(record.ok());
  EXPECT_EQ(record->sha256, cloud.sha256);
  const fs::path fetched = dir / "fetched.ply";
  std::ofstream(fetched, std::ios::binary) << cloud.bytes;
  auto points = mission::ReadPlyCloud(fetched);
  ASSERT_TRUE(points.ok()) << points.status();
  EXPECT_EQ(static_cast<int64_t>(points->size()), mission.summary().map_points());
  // The dense model's files are stored and served like the rest (issue 17).
  ASSERT_GT(mission.summary().dense_keyframes(), 0);
  testing::Download dense = testing::Fetch(*running.stub, "missions/e2e", v1::DENSE_CLOUD_PLY);
  ASSERT_TRUE(dense.status.ok()) << dense.status.error_message();
  auto dense_points = mission::ParsePlyCloudBytes(dense.bytes, "dense_cloud.ply");
  ASSERT_TRUE(dense_points.ok()) << dense_points.status();
  EXPECT_EQ(static_cast<int64_t>(dense_points->size()), mission.summary().dense_points());
  for (v1::ArtifactKind kind : {v1::TRAJECTORY_TRUE_TUM, v1::TRAJECTORY_ESTIMATED_TUM, v1::METRICS_CSV, v1::NBVS_CSV,
                                v1::MESH_PLY, v1::SUMMARY_JSON}) {
    testing::Download artifact = testing::Fetch(*running.stub, "missions/e2e", kind);
    EXPECT_TRUE(artifact.status.ok()) << v1::ArtifactKind_Name(kind) << ": " << artifact.status.error_message();
    EXPECT_EQ(artifact.sha256, storage::Sha256Hex(artifact.bytes)) << v1::ArtifactKind_Name(kind);
  }
  // DownloadCloud is the same file.
  {
    grpc::ClientContext context;
    v1::DownloadCloudRequest request;
    request.set_name("missions/e2e");
    auto reader = running.stub->DownloadCloud(&context, request);
    v1::FileChunk chunk;
    std::string bytes;
    while (reader->Read(&chunk)) bytes += chunk.data();
    ASSERT_TRUE(reader->Finish().ok());
    EXPECT_EQ(bytes, cloud.bytes);
  }

  // Replay after the end: the same history; resuming after a sequence gives only the rest.
  grpc::Status replay_status;
  const auto replay = WatchAll(*running.stub, "missions/e2e", &replay_status);
  ASSERT_TRUE(replay_status.ok());
  ASSERT_EQ(replay.size(), events.size());
  EXPECT_EQ(replay.back().SerializeAsString(), events.back().SerializeAsString());
  const auto tail = WatchAll(*running.stub, "missions/e2e", &replay_status, static_cast<int64_t>(events.size()) - 2);
  ASSERT_EQ(tail.size(), 2u);
  EXPECT_EQ(tail.front().sequence(), static_cast<int64_t>(events.size()) - 1);

  // The ICP comparison of a cloud with itself is a perfect fit.
  v1::CompareMissionsRequest compare;
  compare.set_name("missions/e2e");
  compare.set_reference_name("missions/e2e");
  v1::CompareMissionsResponse comparison;
  ASSERT_TRUE(running.stub->CompareMissions(Deadline(60).get(), compare, &comparison).ok());
  EXPECT_GT(comparison.icp_fitness(), 0.999);
  EXPECT_EQ(comparison.transform_size(), 16);

  // Delete removes it and its files.
  v1::DeleteMissionRequest remove;
  remove.set_name("missions/e2e");
  v1::DeleteMissionResponse removed;
  ASSERT_TRUE(running.stub->DeleteMission(Deadline().get(), remove, &removed).ok());
  EXPECT_EQ(running.stub->GetMission(Deadline().get(), get, &mission).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_FALSE(fs::exists(record->path));
}

TEST(ReconServiceTest, ListPagesOver25MissionsNewestFirst) {
  const fs::path dir = testing::FreshDir("");
  ServerOptions options = OptionsIn(dir, 1);
  testing::RunningServer running = testing::StartServer(options);
  ASSERT_NE(running.stub, nullptr);
  for (int i = 0; i < 25; ++i) {
    v1::Mission created;
    ASSERT_TRUE(Create(*running.stub, ShortSpec(30.0), &created, absl::StrCat("list-", i)).ok());
    v1::CancelMissionRequest cancel;
    cancel.set_name(created.name());
    v1::Mission cancelled;
    ASSERT_TRUE(running.stub->CancelMission(Deadline().get(), cancel, &cancelled).ok());
  }
  std::vector<std::string> names;
  std::string token;
  int pages = 0;
  do {
    v1::ListMissionsRequest request;
    request.set_page_size(10);
    request.set_page_token(token);
    v1::ListMissionsResponse response;
    ASSERT_TRUE(running.stub->ListMissions(Deadline().get(), request, &response).ok());
    for (const auto& m : response.missions()) names.push_back(m.name());
    token = response.next_page_token();
    ++pages;
  } while (!token.empty() && pages < 10);
  EXPECT_EQ(pages, 3);
  ASSERT_EQ(names.size(), 25u);
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), 25u);
  EXPECT_EQ(names.front(), "missions/list-24");
  EXPECT_EQ(names.back(), "missions/list-0");

  for (int i = 0; i < 25; ++i) {
    EXPECT_EQ(WaitForEnd(*running.stub, absl::StrCat("missions/list-", i), 120).state(), v1::Mission::CANCELLED);
  }
  v1::ListMissionsRequest filtered;
  filtered.set_filter("state=CANCELLED");
  filtered.set_page_size(100);
  v1::ListMissionsResponse all_cancelled;
  ASSERT_TRUE(running.stub->ListMissions(Deadline().get(), filtered, &all_cancelled).ok());
  EXPECT_EQ(all_cancelled.missions_size(), 25);
  EXPECT_TRUE(all_cancelled.next_page_token().empty());
}

TEST(ReconServiceTest, SixMissionsOnTwoWorkersAndFiftyWatchersAgree) {
  const fs::path dir = testing::FreshDir("");
  testing::RunningServer running = testing::StartServer(OptionsIn(dir, 2));
  ASSERT_NE(running.stub, nullptr);
  std::vector<std::string> names;
  for (int i = 0; i < 6; ++i) {
    v1::MissionSpec spec = ShortSpec(3.0);
    spec.set_seed(100 + i);
    v1::Mission created;
    ASSERT_TRUE(Create(*running.stub, spec, &created).ok());
    names.push_back(created.name());
  }
  // 50 watchers of the first mission, some joining after it started.
  std::vector<std::vector<v1::MissionEvent>> seen(50);
  std::vector<grpc::Status> statuses(50);
  std::vector<std::thread> watchers;
  for (int w = 0; w < 50; ++w) {
    watchers.emplace_back([&, w] {
      if (w % 5 == 4) std::this_thread::sleep_for(std::chrono::milliseconds(100 * w));
      seen[static_cast<size_t>(w)] = WatchAll(*running.stub, names[0], &statuses[static_cast<size_t>(w)]);
    });
  }
  for (auto& t : watchers) t.join();
  auto state_changes = [](const std::vector<v1::MissionEvent>& events) {
    std::vector<std::string> out;
    for (const auto& e : events) {
      if (e.has_state_change() || e.has_completion()) out.push_back(absl::StrCat(e.sequence(), ":", e.DebugString()));
    }
    return out;
  };
  const auto reference = state_changes(seen[0]);
  ASSERT_FALSE(reference.empty());
  for (int w = 0; w < 50; ++w) {
    EXPECT_TRUE(statuses[static_cast<size_t>(w)].ok()) << w << ": " << statuses[static_cast<size_t>(w)].error_message();
    EXPECT_EQ(state_changes(seen[static_cast<size_t>(w)]), reference) << "watcher " << w;
    ASSERT_FALSE(seen[static_cast<size_t>(w)].empty());
    EXPECT_TRUE(seen[static_cast<size_t>(w)].back().has_completion());
  }
  for (const std::string& name : names) {
    const v1::Mission mission = WaitForEnd(*running.stub, name);
    EXPECT_EQ(mission.state(), v1::Mission::SUCCEEDED) << name << ": " << mission.error();
    EXPECT_GT(mission.summary().map_points(), 100) << name;
    EXPECT_NEAR(mission.summary().sim_time_s(), 3.0, 0.2) << name;
  }
}

TEST(ReconServiceTest, CancelStopsARunningMissionAndKeepsWhatWasBuilt) {
  const fs::path dir = testing::FreshDir("");
  testing::RunningServer running = testing::StartServer(OptionsIn(dir, 1));
  ASSERT_NE(running.stub, nullptr);
  v1::Mission created;
  ASSERT_TRUE(Create(*running.stub, ShortSpec(600.0), &created, "long").ok());
  // Wait for two metrics samples, then cancel.
  grpc::ClientContext context;
  v1::WatchMissionRequest watch;
  watch.set_name("missions/long");
  auto reader = running.stub->WatchMission(&context, watch);
  v1::MissionEvent event;
  int samples = 0;
  while (samples < 2 && reader->Read(&event)) samples += event.has_metrics() ? 1 : 0;
  ASSERT_EQ(samples, 2);
  v1::CancelMissionRequest cancel;
  cancel.set_name("missions/long");
  v1::Mission after_cancel;
  ASSERT_TRUE(running.stub->CancelMission(Deadline().get(), cancel, &after_cancel).ok());
  v1::MissionEvent last;
  while (reader->Read(&event)) last = event;
  EXPECT_TRUE(reader->Finish().ok());
  ASSERT_TRUE(last.has_completion());
  EXPECT_EQ(last.completion().state(), v1::Mission::CANCELLED);
  const v1::Mission ended = WaitForEnd(*running.stub, "missions/long");
  EXPECT_EQ(ended.state(), v1::Mission::CANCELLED);
  EXPECT_EQ(ended.summary().termination_reason(), v1::CANCELLED_BY_USER);
  EXPECT_LT(ended.summary().sim_time_s(), 60.0);
  EXPECT_GT(ended.summary().map_points(), 0);
  EXPECT_TRUE(testing::Fetch(*running.stub, "missions/long", v1::CLOUD_PLY).status.ok());
  // Cancelling again, or deleting... the former is a disallowed transition.
  EXPECT_EQ(running.stub->CancelMission(Deadline().get(), cancel, &after_cancel).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
}

TEST(ReconServiceTest, RunningMissionCannotBeDeletedAndAWatcherHangingUpDoesNotCancelIt) {
  const fs::path dir = testing::FreshDir("");
  testing::RunningServer running = testing::StartServer(OptionsIn(dir, 1));
  ASSERT_NE(running.stub, nullptr);
  v1::Mission created;
  ASSERT_TRUE(Create(*running.stub, ShortSpec(4.0), &created, "busy").ok());
  {
    grpc::ClientContext context;
    v1::WatchMissionRequest watch;
    watch.set_name("missions/busy");
    auto reader = running.stub->WatchMission(&context, watch);
    v1::MissionEvent event;
    ASSERT_TRUE(reader->Read(&event));
    context.TryCancel();  // the watcher hangs up
  }
  v1::DeleteMissionRequest remove;
  remove.set_name("missions/busy");
  v1::DeleteMissionResponse removed;
  const grpc::Status refused = running.stub->DeleteMission(Deadline().get(), remove, &removed);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(refused.error_message(), HasSubstr("cancel it"));
  EXPECT_EQ(WaitForEnd(*running.stub, "missions/busy").state(), v1::Mission::SUCCEEDED);
}

}  // namespace
}  // namespace uavrecon::server
