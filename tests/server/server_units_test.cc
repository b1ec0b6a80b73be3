// Unit tests of the server's parts: asset policy, per-watcher queue, worker pool.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <thread>

#include "server/asset_policy.h"
#include "server/mission_worker_pool.h"
#include "server/replay_buffer.h"
#include "server/watch_queue.h"
#include "tests/server/server_test_support.h"

namespace uavrecon::server {
namespace {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

v1::MissionSpec WithMesh(const std::string& path) {
  v1::MissionSpec spec;
  spec.mutable_scene()->mutable_object()->mutable_mesh()->set_path(path);
  return spec;
}

TEST(AssetPolicyTest, ResolvesInsideAssetsAndUploads) {
  const fs::path dir = testing::FreshDir("");
  fs::create_directories(dir / "assets" / "meshes");
  fs::create_directories(dir / "uploads");
  std::ofstream(dir / "assets" / "meshes" / "part.obj") << "v 0 0 0\n";
  std::ofstream(dir / "uploads" / "mine.obj") << "v 0 0 0\n";
  fs::create_symlink("part.obj", dir / "assets" / "meshes" / "alias.obj");  // inside: fine
  AssetPolicy policy(dir / "assets");
  auto in_assets = policy.Resolve(WithMesh("meshes/part.obj"), dir / "uploads");
  ASSERT_TRUE(in_assets.ok()) << in_assets.status();
  EXPECT_EQ(in_assets->scene().object().mesh().path(), fs::canonical(dir / "assets/meshes/part.obj").string());
  auto alias = policy.Resolve(WithMesh("meshes/alias.obj"), dir / "uploads");
  ASSERT_TRUE(alias.ok()) << alias.status();
  auto uploaded = policy.Resolve(WithMesh("mine.obj"), dir / "uploads");
  ASSERT_TRUE(uploaded.ok()) << uploaded.status();
  EXPECT_EQ(uploaded->scene().object().mesh().path(), fs::canonical(dir / "uploads/mine.obj").string());
  EXPECT_THAT(policy.Resolve(WithMesh("meshes/none.obj"), dir / "uploads").status().message(),
              HasSubstr("does not exist"));
  EXPECT_THAT(policy.Resolve(WithMesh("meshes"), dir / "uploads").status().message(), HasSubstr("regular file"));
}

TEST(AssetPolicyTest, WithoutAnAssetsFolderOnlyUploadsResolve) {
  const fs::path dir = testing::FreshDir("");
  AssetPolicy policy("");
  const absl::Status status = policy.Resolve(WithMesh("part.obj"), dir / "uploads").status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("--assets-dir"));
  v1::MissionSpec builtin;  // no files named: nothing to resolve
  EXPECT_TRUE(policy.Resolve(builtin, dir / "uploads").ok());
}

TEST(CheckUploadsTest, NamesSizesAndDuplicates) {
  google::protobuf::RepeatedPtrField<v1::AssetUpload> uploads;
  auto* a = uploads.Add();
  a->set_name("tex.png");
  a->set_content("1234");
  EXPECT_TRUE(CheckUploads(uploads, 10).ok());
  EXPECT_THAT(CheckUploads(uploads, 3).status().message(), HasSubstr("limit of 3 bytes"));
  auto* b = uploads.Add();
  b->set_name("tex.png");
  EXPECT_THAT(CheckUploads(uploads, 100).status().message(), HasSubstr("twice"));
  for (const char* bad : {".hidden", "a/b.png", "", "sp ace.png"}) {
    b->set_name(bad);
    EXPECT_EQ(CheckUploads(uploads, 100).status().code(), absl::StatusCode::kInvalidArgument) << bad;
  }
}

v1::MissionEvent Metrics(int64_t sequence) {
  v1::MissionEvent event;
  event.set_sequence(sequence);
  event.mutable_metrics()->set_map_points(sequence);
  return event;
}

TEST(WatchQueueTest, DropsDuplicatesAndCoalescesOnlyMetrics) {
  WatchQueue queue(/*after_sequence=*/2, /*capacity=*/3);
  EXPECT_FALSE(queue.Push(Metrics(1)));
  EXPECT_TRUE(queue.Push(Metrics(3)));
  EXPECT_FALSE(queue.Push(Metrics(3)));
  v1::MissionEvent state;
  state.set_sequence(4);
  state.mutable_state_change()->set_state(v1::Mission::RUNNING);
  queue.Push(state);
  queue.Push(Metrics(5));
  queue.Push(Metrics(6));  // over capacity: the oldest sample (3) goes
  v1::MissionEvent done;
  done.set_sequence(7);
  done.mutable_completion()->set_state(v1::Mission::SUCCEEDED);
  queue.Push(done);  // over capacity again: sample 5 goes
  EXPECT_TRUE(queue.completion_seen());
  EXPECT_EQ(queue.dropped_metrics(), 2);
  std::vector<int64_t> order;
  while (auto e = queue.Pop()) order.push_back(e->sequence());
  EXPECT_EQ(order, (std::vector<int64_t>{4, 6, 7}));
}

TEST(WatchQueueTest, NeverDropsStateChangesEvenWhenFull) {
  WatchQueue queue(0, 2);
  for (int i = 1; i <= 10; ++i) {
    v1::MissionEvent log;
    log.set_sequence(i);
    log.mutable_log()->set_text("x");
    queue.Push(log);
  }
  EXPECT_EQ(queue.size(), 10u);
}

// Live events that arrive while the history is read (sequences 4 and 5, while the stored
// history holds 2..4) come after the history, once each; without holding them back, 4 and 5
// would be accepted first and the history's 2 and 3 dropped as old.
TEST(ReplayBufferTest, HistoryFirstThenHeldBackLiveEventsWithoutDuplicates) {
  ReplayBuffer buffer(/*after_sequence=*/1, /*capacity=*/100);
  EXPECT_FALSE(buffer.OnLive(Metrics(4)));
  EXPECT_FALSE(buffer.OnLive(Metrics(5)));
  EXPECT_TRUE(buffer.queue().empty());
  buffer.FinishReplay({Metrics(2), Metrics(3), Metrics(4)});
  EXPECT_TRUE(buffer.OnLive(Metrics(6)));
  std::vector<int64_t> order;
  while (auto e = buffer.queue().Pop()) order.push_back(e->sequence());
  EXPECT_EQ(order, (std::vector<int64_t>{2, 3, 4, 5, 6}));
}

TEST(MissionWorkerPoolTest, RunsInOrderCancelsQueuedAndBoundsTheQueue) {
  std::mutex mutex;
  std::vector<std::string> ran;
  std::atomic<bool> release{false};
  MissionWorkerPool pool(1, 2, [&](const std::string& id, const mission::CancelToken& cancel) {
    while (!release.load() && !cancel.cancelled()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::lock_guard lock(mutex);
    ran.push_back(id);
  });
  ASSERT_TRUE(pool.Enqueue("a").ok());
  while (pool.running() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(pool.Enqueue("b").ok());
  ASSERT_TRUE(pool.Enqueue("c").ok());
  EXPECT_EQ(pool.Enqueue("d").code(), absl::StatusCode::kResourceExhausted);
  EXPECT_TRUE(pool.Enqueue("d", /*ignore_capacity=*/true).ok());
  EXPECT_EQ(pool.Cancel("c"), MissionWorkerPool::CancelOutcome::kRemovedFromQueue);
  EXPECT_EQ(pool.Cancel("zzz"), MissionWorkerPool::CancelOutcome::kNotHere);
  EXPECT_EQ(pool.Cancel("a"), MissionWorkerPool::CancelOutcome::kSignalledRunning);
  release = true;
  while (pool.running() + pool.queued() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  pool.Shutdown(absl::Seconds(1));
  EXPECT_EQ(ran, (std::vector<std::string>{"a", "b", "d"}));
  EXPECT_EQ(pool.Enqueue("e").code(), absl::StatusCode::kUnavailable);
}

TEST(MissionWorkerPoolTest, ShutdownCancelsRunningAfterTheGracePeriod) {
  std::atomic<bool> was_cancelled{false};
  MissionWorkerPool pool(2, 4, [&](const std::string&, const mission::CancelToken& cancel) {
    while (!cancel.cancelled()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    was_cancelled = true;
  });
  ASSERT_TRUE(pool.Enqueue("forever").ok());
  while (pool.running() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  pool.Shutdown(absl::Milliseconds(50));
  EXPECT_TRUE(was_cancelled.load());
}

}  // namespace
}  // namespace uavrecon::server
