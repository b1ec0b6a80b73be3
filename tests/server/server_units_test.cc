// Unit tests of the server's parts: asset policy, per-watcher queue, worker pool.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "server/asset_policy.h"
#include "server/host_port.h"
#include "server/mission_worker_pool.h"
#include "server/recon_server.h"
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
  // Capacity 2, then ten events that are not metrics (state changes, NBV plans, log lines)
  // with metrics samples between them: every non-metrics event stays, in order, and only
  // samples are dropped to make room.
  WatchQueue queue(0, 2);
  std::vector<int64_t> kept;
  int64_t sequence = 0;
  for (int i = 0; i < 10; ++i) {
    v1::MissionEvent event;
    event.set_sequence(++sequence);
    if (i % 3 == 0) {
      event.mutable_state_change()->set_state(v1::Mission::RUNNING);
      event.mutable_state_change()->set_reason(absl::StrCat("phase ", i));
    } else if (i % 3 == 1) {
      event.mutable_nbv_plan()->set_round(i);
    } else {
      event.mutable_log()->set_text("x");
    }
    ASSERT_TRUE(queue.Push(event));
    kept.push_back(sequence);
    ASSERT_TRUE(queue.Push(Metrics(++sequence)));
  }
  EXPECT_EQ(queue.dropped_metrics(), 9);  // all samples but the newest
  kept.push_back(sequence);
  std::vector<int64_t> order;
  int state_changes = 0;
  while (auto e = queue.Pop()) {
    order.push_back(e->sequence());
    if (e->has_state_change()) ++state_changes;
  }
  EXPECT_EQ(order, kept);
  EXPECT_EQ(state_changes, 4);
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
  auto created = MissionWorkerPool::Create(1, 2, [&](const std::string& id, const mission::CancelToken& cancel) {
    while (!release.load() && !cancel.cancelled()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::lock_guard lock(mutex);
    ran.push_back(id);
  });
  ASSERT_TRUE(created.ok()) << created.status();
  MissionWorkerPool& pool = **created;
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
  auto created = MissionWorkerPool::Create(2, 4, [&](const std::string&, const mission::CancelToken& cancel) {
    while (!cancel.cancelled()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    was_cancelled = true;
  });
  ASSERT_TRUE(created.ok()) << created.status();
  MissionWorkerPool& pool = **created;
  ASSERT_TRUE(pool.Enqueue("forever").ok());
  while (pool.running() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  pool.Shutdown(absl::Milliseconds(50));
  EXPECT_TRUE(was_cancelled.load());
}

TEST(MissionWorkerPoolTest, CreateRefusesWhatItsContractExcludes) {
  const MissionWorkerPool::RunFunction run = [](const std::string&, const mission::CancelToken&) {};
  auto no_workers = MissionWorkerPool::Create(0, 4, run);
  EXPECT_EQ(no_workers.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(no_workers.status().message()), HasSubstr("workers must be >= 1, got 0"));
  auto negative_queue = MissionWorkerPool::Create(1, -1, run);
  EXPECT_THAT(std::string(negative_queue.status().message()), HasSubstr("queue_capacity must be >= 0, got -1"));
  EXPECT_EQ(MissionWorkerPool::Create(1, 0, nullptr).status().code(), absl::StatusCode::kInvalidArgument);
  auto zero_capacity = MissionWorkerPool::Create(1, 0, run);
  ASSERT_TRUE(zero_capacity.ok()) << zero_capacity.status();
  EXPECT_EQ((*zero_capacity)->Enqueue("a").code(), absl::StatusCode::kResourceExhausted);
}

TEST(ServerOptionsTest, DefaultsAreValidAndEveryBadOptionIsNamed) {
  EXPECT_TRUE(ValidateServerOptions(ServerOptions()).ok());
  ServerOptions bad;
  bad.workers = 0;
  bad.mission_threads = 3;
  bad.queue_capacity = -2;
  bad.max_attempts = 0;
  bad.grpc_address = "localhost";
  bad.data_dir.clear();
  bad.assets_dir = "/nonexistent/uavrecon-assets";
  bad.limits.max_page_size = 10;
  bad.limits.default_page_size = 11;
  bad.limits.max_upload_bytes = -1;
  bad.limits.watch_queue_capacity = 0;
  bad.limits.cost.max_camera_frames = 0;
  const absl::Status status = ValidateServerOptions(bad);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  const std::string message(status.message());
  for (const char* expected :
       {"workers must be >= 1, got 0", "mission_threads must be 1 or 2, got 3", "queue_capacity must be >= 0, got -2", "max_attempts must be >= 1, got 0",
        "grpc_address 'localhost' must be HOST:PORT", "data_dir must not be empty",
        "assets_dir '/nonexistent/uavrecon-assets' is not a folder",
        "limits.default_page_size must be in [1, max_page_size = 10], got 11",
        "limits.max_upload_bytes must be in [0, 1073741824], got -1", "limits.watch_queue_capacity must be >= 1",
        "limits.cost.max_camera_frames must be a finite number > 0, got 0"}) {
    EXPECT_THAT(message, HasSubstr(expected));
  }
  ServerOptions bad_port;
  bad_port.grpc_address = "127.0.0.1:70000";
  EXPECT_THAT(std::string(ValidateServerOptions(bad_port).message()), HasSubstr("port in 0..65535"));
}

TEST(HostPortTest, SplitsAtTheLastColon) {
  absl::StatusOr<HostPort> v4 = ParseHostPort("f", "127.0.0.1:0");
  ASSERT_TRUE(v4.ok()) << v4.status();
  EXPECT_EQ(v4->host, "127.0.0.1");
  EXPECT_EQ(v4->port, 0);
  absl::StatusOr<HostPort> v6 = ParseHostPort("f", "[::1]:50051");
  ASSERT_TRUE(v6.ok()) << v6.status();
  EXPECT_EQ(v6->host, "[::1]");
  EXPECT_EQ(v6->port, 50051);
  for (const char* bad : {"", ":80", "host", "host:", "host:x", "host:-1", "host:65536"}) {
    EXPECT_EQ(ParseHostPort("grpc_address", bad).status().code(), absl::StatusCode::kInvalidArgument) << bad;
  }
}

}  // namespace
}  // namespace uavrecon::server
