// MissionService through its transport-neutral API, without gRPC or HTTP: validation,
// queueing, the cancel and delete transitions, and paging. No mission is simulated: the worker
// pool's run function stands in for the executor (it starts the attempt, holds the mission
// RUNNING until it is cancelled or released, and ends it), so every state is reached at once.
#include "server/mission_service.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "tests/server/server_test_support.h"

namespace uavrecon::server {
namespace {
namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

class MissionServiceTest : public ::testing::Test {
 protected:
  // One worker; `queue_capacity` missions may wait behind the one it holds.
  void StartService(int queue_capacity, ServiceLimits limits = {}) {
    auto repository = storage::MissionRepository::Open(testing::FreshDir("") / "data");
    ASSERT_TRUE(repository.ok()) << repository.status();
    repository_ = *std::move(repository);
    assets_ = std::make_unique<AssetPolicy>("");
    executor_ = std::make_unique<MissionExecutor>(repository_.get(), &hub_, assets_.get(), &live_clouds_);
    auto pool = MissionWorkerPool::Create(1, queue_capacity, [this](const std::string& id, const mission::CancelToken& cancel) {
      if (!repository_->StartAttempt(id).ok()) return;  // cancelled while queued
      started_.fetch_add(1);
      while (!release_.load() && !cancel.cancelled()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      (void)repository_->FinishMission(id, cancel.cancelled() ? v1::Mission::CANCELLED : v1::Mission::SUCCEEDED, "",
                                       nullptr, {}, {});
    });
    ASSERT_TRUE(pool.ok()) << pool.status();
    pool_ = *std::move(pool);
    service_ = std::make_unique<MissionService>(repository_.get(), &hub_, pool_.get(), executor_.get(), assets_.get(),
                                                &live_clouds_, limits);
  }
  void TearDown() override {
    if (pool_ != nullptr) pool_->Shutdown(absl::ZeroDuration());
  }

  static v1::CreateMissionRequest Request(const std::string& mission_id, const std::string& request_id = "") {
    v1::CreateMissionRequest request;
    *request.mutable_mission()->mutable_spec() = testing::ShortSpec();
    request.set_mission_id(mission_id);
    request.set_request_id(request_id);
    return request;
  }
  v1::Mission::State StateOf(const std::string& id) {
    absl::StatusOr<v1::Mission> mission = service_->Get("missions/" + id);
    EXPECT_TRUE(mission.ok()) << mission.status();
    return mission.ok() ? mission->state() : v1::Mission::STATE_UNSPECIFIED;
  }
  void WaitForState(const std::string& id, v1::Mission::State state) {
    while (StateOf(id) != state) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  int Stored() {
    absl::StatusOr<v1::ListMissionsResponse> all = service_->List(v1::ListMissionsRequest());
    EXPECT_TRUE(all.ok()) << all.status();
    return all.ok() ? all->missions_size() : -1;
  }

  std::unique_ptr<storage::MissionRepository> repository_;
  EventHub hub_;
  LiveClouds live_clouds_;
  std::unique_ptr<AssetPolicy> assets_;
  std::unique_ptr<MissionExecutor> executor_;
  std::atomic<int> started_{0};
  std::atomic<bool> release_{false};
  std::unique_ptr<MissionWorkerPool> pool_;
  std::unique_ptr<MissionService> service_;
};

TEST_F(MissionServiceTest, CreateRefusesBadRequestsNamingTheFieldAndStoresNothing) {
  ServiceLimits limits;
  limits.max_upload_bytes = 64;
  ASSERT_NO_FATAL_FAILURE(StartService(4, limits));
  auto code_and_message = [&](const v1::CreateMissionRequest& request) {
    const absl::Status status = service_->Create(request).status();
    return absl::StrCat(absl::StatusCodeToString(status.code()), ": ", status.message());
  };
  EXPECT_THAT(code_and_message(v1::CreateMissionRequest()), HasSubstr("INVALID_ARGUMENT: mission.spec is required"));
  EXPECT_THAT(code_and_message(Request("Not/OK")), HasSubstr("INVALID_ARGUMENT: mission_id 'Not/OK'"));

  v1::CreateMissionRequest bad_label = Request("a");
  (*bad_label.mutable_mission()->mutable_labels())["Bad Key"] = "x";
  EXPECT_THAT(code_and_message(bad_label), HasSubstr("INVALID_ARGUMENT: mission.labels: key 'Bad Key'"));
  v1::CreateMissionRequest long_value = Request("a");
  (*long_value.mutable_mission()->mutable_labels())["sweep"] = std::string(257, 'x');
  EXPECT_THAT(code_and_message(long_value), HasSubstr("INVALID_ARGUMENT: mission.labels[sweep]"));
  // Issue 22: 10,000 labels were accepted over gRPC.
  v1::CreateMissionRequest many_labels = Request("a");
  auto& labels = *many_labels.mutable_mission()->mutable_labels();
  for (int i = 0; i < 10000; ++i) labels.insert({absl::StrCat("k", i), std::string(1, 'v')});
  EXPECT_THAT(code_and_message(many_labels), HasSubstr("INVALID_ARGUMENT: mission.labels: at most 64 labels, got 10000"));

  v1::CreateMissionRequest bad_spec = Request("a");
  bad_spec.mutable_mission()->mutable_spec()->mutable_camera()->set_width_px(0);
  bad_spec.mutable_mission()->mutable_spec()->mutable_planner()->set_voxel_resolution_m(-0.4);
  const std::string spec_problems = code_and_message(bad_spec);
  EXPECT_THAT(spec_problems, HasSubstr("INVALID_ARGUMENT: mission.spec is not valid"));
  EXPECT_THAT(spec_problems, HasSubstr("camera.width_px"));
  EXPECT_THAT(spec_problems, HasSubstr("planner.voxel_resolution_m"));

  // Issue 22: a valid spec that asked for 1.6e10 ground-truth samples crash-looped the server.
  v1::CreateMissionRequest costly = Request("a");
  auto* cylinder = costly.mutable_mission()->mutable_spec()->mutable_scene()->mutable_object()->mutable_cylinder();
  costly.mutable_mission()->mutable_spec()->mutable_scene()->mutable_object()->set_shape(v1::CYLINDER);
  cylinder->set_radius_m(100);
  cylinder->set_height_m(200);
  costly.mutable_mission()->mutable_spec()->mutable_planner()->set_polar_radius_m(110);
  costly.mutable_mission()->mutable_spec()->mutable_vehicle()->mutable_start_pose()->mutable_position_m()->set_x(110);
  costly.mutable_mission()->mutable_spec()->mutable_vehicle()->mutable_start_pose()->mutable_position_m()->set_y(0);
  costly.mutable_mission()->mutable_spec()->mutable_eval()->set_ground_truth_density_per_m2(1e5);
  EXPECT_THAT(code_and_message(costly),
              HasSubstr("eval.ground_truth_density_per_m2 of 100000 per m^2 over the object's"));

  v1::CreateMissionRequest too_big = Request("a");
  v1::AssetUpload* upload = too_big.add_assets();
  upload->set_name("mesh.obj");
  upload->set_content(std::string(65, 'v'));
  EXPECT_THAT(code_and_message(too_big), HasSubstr("INVALID_ARGUMENT"));
  EXPECT_THAT(code_and_message(too_big), HasSubstr("limit of 64 bytes"));

  v1::CreateMissionRequest mesh = Request("a");
  mesh.mutable_mission()->mutable_spec()->mutable_scene()->mutable_object()->set_shape(v1::MESH);
  mesh.mutable_mission()->mutable_spec()->mutable_scene()->mutable_object()->mutable_mesh()->set_path("part.obj");
  EXPECT_THAT(code_and_message(mesh), HasSubstr("INVALID_ARGUMENT"));  // no such upload, no assets folder

  // Issue 22: the error for a bad upload showed the server's absolute staging path.
  v1::CreateMissionRequest broken_mesh = mesh;
  v1::AssetUpload* broken = broken_mesh.add_assets();
  broken->set_name("part.obj");
  broken->set_content("not a mesh");
  const std::string broken_message = code_and_message(broken_mesh);
  EXPECT_THAT(broken_message, HasSubstr("INVALID_ARGUMENT"));
  EXPECT_THAT(broken_message, HasSubstr("part.obj"));
  EXPECT_THAT(broken_message, ::testing::Not(HasSubstr(".staging-")));
  EXPECT_THAT(broken_message, ::testing::Not(HasSubstr(repository_->data_dir().string())));

  EXPECT_EQ(Stored(), 0);
  EXPECT_EQ(started_.load(), 0);
}

TEST_F(MissionServiceTest, CreateStoresPendingQueuesInOrderAndRefusesAFullQueue) {
  ASSERT_NO_FATAL_FAILURE(StartService(/*queue_capacity=*/2));
  absl::StatusOr<v1::Mission> first = service_->Create(Request("first"));
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ(first->name(), "missions/first");
  EXPECT_EQ(first->state(), v1::Mission::PENDING);
  WaitForState("first", v1::Mission::RUNNING);  // the worker took it
  ASSERT_TRUE(service_->Create(Request("second")).ok());
  ASSERT_TRUE(service_->Create(Request("third")).ok());
  const absl::Status full = service_->Create(Request("fourth")).status();
  EXPECT_EQ(full.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(full.message(), HasSubstr("run queue is full"));
  EXPECT_EQ(service_->Get("missions/fourth").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(StateOf("second"), v1::Mission::PENDING);
  EXPECT_EQ(StateOf("third"), v1::Mission::PENDING);

  release_ = true;  // FIFO: second, then third
  WaitForState("third", v1::Mission::SUCCEEDED);
  EXPECT_EQ(StateOf("first"), v1::Mission::SUCCEEDED);
  EXPECT_EQ(StateOf("second"), v1::Mission::SUCCEEDED);
  EXPECT_EQ(started_.load(), 3);
}

TEST_F(MissionServiceTest, ARetriedRequestIdReturnsTheFirstMissionAndQueuesItOnce) {
  ASSERT_NO_FATAL_FAILURE(StartService(4));
  absl::StatusOr<v1::Mission> first = service_->Create(Request("", "req-1"));
  ASSERT_TRUE(first.ok()) << first.status();
  absl::StatusOr<v1::Mission> retry = service_->Create(Request("", "req-1"));
  ASSERT_TRUE(retry.ok()) << retry.status();
  EXPECT_EQ(retry->name(), first->name());
  EXPECT_EQ(Stored(), 1);
  const absl::Status taken = service_->Create(Request(first->name().substr(9), "req-2")).status();
  EXPECT_EQ(taken.code(), absl::StatusCode::kAlreadyExists);
  release_ = true;
  const std::string id = first->name().substr(std::string("missions/").size());
  WaitForState(id, v1::Mission::SUCCEEDED);
  pool_->Shutdown(absl::Seconds(60));  // every queued run has returned
  EXPECT_EQ(started_.load(), 1);
}

TEST_F(MissionServiceTest, CancelEndsAQueuedMissionAtOnceAndSignalsARunningOne) {
  ASSERT_NO_FATAL_FAILURE(StartService(4));
  ASSERT_TRUE(service_->Create(Request("running")).ok());
  WaitForState("running", v1::Mission::RUNNING);
  ASSERT_TRUE(service_->Create(Request("queued")).ok());

  absl::StatusOr<v1::Mission> queued = service_->Cancel("missions/queued");
  ASSERT_TRUE(queued.ok()) << queued.status();
  EXPECT_EQ(queued->state(), v1::Mission::CANCELLED);
  EXPECT_EQ(queued->summary().termination_reason(), v1::CANCELLED_BY_USER);
  EXPECT_THAT(queued->summary().message(), HasSubstr("cancelled before it started"));
  absl::StatusOr<std::vector<v1::MissionEvent>> events = repository_->ListEvents("queued", 0, 100);
  ASSERT_TRUE(events.ok()) << events.status();
  ASSERT_FALSE(events->empty());
  EXPECT_TRUE(events->back().has_completion());  // a watcher of it sees the end

  absl::StatusOr<v1::Mission> running = service_->Cancel("missions/running");
  ASSERT_TRUE(running.ok()) << running.status();
  EXPECT_EQ(running->state(), v1::Mission::RUNNING);  // signalled; it ends on its own
  WaitForState("running", v1::Mission::CANCELLED);

  const absl::Status again = service_->Cancel("missions/queued").status();
  EXPECT_EQ(again.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(again.message(), HasSubstr("'queued' has already ended (CANCELLED)"));
  EXPECT_EQ(service_->Cancel("missions/nobody").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(service_->Cancel("nobody").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(started_.load(), 1);  // the queued one never ran
}

// A mission in the store but in no queue (as after a restart, before it is queued again)
// is cancelled as a queued one.
TEST_F(MissionServiceTest, CancelEndsAStoredMissionThatNoWorkerKnows) {
  ASSERT_NO_FATAL_FAILURE(StartService(4));
  v1::Mission mission;
  *mission.mutable_spec() = testing::ShortSpec();
  ASSERT_TRUE(repository_->CreateMission(mission, "orphan", "").ok());
  absl::StatusOr<v1::Mission> cancelled = service_->Cancel("missions/orphan");
  ASSERT_TRUE(cancelled.ok()) << cancelled.status();
  EXPECT_EQ(cancelled->state(), v1::Mission::CANCELLED);
}

TEST_F(MissionServiceTest, DeleteNeedsAnEndedMission) {
  ASSERT_NO_FATAL_FAILURE(StartService(4));
  ASSERT_TRUE(service_->Create(Request("running")).ok());
  WaitForState("running", v1::Mission::RUNNING);
  ASSERT_TRUE(service_->Create(Request("pending")).ok());
  for (const char* id : {"running", "pending"}) {
    const absl::Status status = service_->Delete(absl::StrCat("missions/", id));
    EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition) << id << ": " << status;
  }
  ASSERT_TRUE(service_->Cancel("missions/pending").ok());
  EXPECT_TRUE(service_->Delete("missions/pending").ok());
  EXPECT_EQ(service_->Get("missions/pending").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(service_->Delete("missions/pending").code(), absl::StatusCode::kNotFound);
  const absl::Status bad_name = service_->Delete("missions/Bad_Id");
  EXPECT_EQ(bad_name.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(bad_name.message(), HasSubstr("name 'missions/Bad_Id'"));
  EXPECT_EQ(StateOf("running"), v1::Mission::RUNNING);
}

TEST_F(MissionServiceTest, ListPagesNewestFirstWithDefaultAndCappedPageSizes) {
  ServiceLimits limits;
  limits.default_page_size = 2;
  limits.max_page_size = 3;
  ASSERT_NO_FATAL_FAILURE(StartService(8, limits));
  for (int i = 1; i <= 7; ++i) ASSERT_TRUE(service_->Create(Request(absl::StrCat("m", i))).ok()) << i;

  absl::StatusOr<v1::ListMissionsResponse> by_default = service_->List(v1::ListMissionsRequest());
  ASSERT_TRUE(by_default.ok()) << by_default.status();
  ASSERT_EQ(by_default->missions_size(), 2);
  EXPECT_EQ(by_default->missions(0).name(), "missions/m7");
  EXPECT_EQ(by_default->missions(1).name(), "missions/m6");

  std::vector<std::string> names;
  v1::ListMissionsRequest request;
  request.set_page_size(100);  // capped at 3
  do {
    absl::StatusOr<v1::ListMissionsResponse> page = service_->List(request);
    ASSERT_TRUE(page.ok()) << page.status();
    EXPECT_LE(page->missions_size(), 3);
    for (const v1::Mission& m : page->missions()) names.push_back(m.name());
    request.set_page_token(page->next_page_token());
  } while (!request.page_token().empty());
  EXPECT_EQ(names, (std::vector<std::string>{"missions/m7", "missions/m6", "missions/m5", "missions/m4", "missions/m3",
                                             "missions/m2", "missions/m1"}));

  v1::ListMissionsRequest negative;
  negative.set_page_size(-1);
  const absl::Status status = service_->List(negative).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("page_size must not be negative, got -1"));
  v1::ListMissionsRequest bad_token;
  bad_token.set_page_token("not-a-token");
  EXPECT_EQ(service_->List(bad_token).status().code(), absl::StatusCode::kInvalidArgument);
  WaitForState("m1", v1::Mission::RUNNING);  // held by the one worker
  v1::ListMissionsRequest pending;
  pending.set_filter("state=PENDING");
  pending.set_page_size(10);  // capped at 3: two pages hold the six waiting missions
  int queued = 0;
  do {
    absl::StatusOr<v1::ListMissionsResponse> page = service_->List(pending);
    ASSERT_TRUE(page.ok()) << page.status();
    EXPECT_LE(page->missions_size(), 3);
    for (const v1::Mission& m : page->missions()) {
      EXPECT_EQ(m.state(), v1::Mission::PENDING) << m.name();
      ++queued;
    }
    pending.set_page_token(page->next_page_token());
  } while (!pending.page_token().empty());
  EXPECT_EQ(queued, 6);
}

TEST_F(MissionServiceTest, WatchArtifactAndNameChecks) {
  ASSERT_NO_FATAL_FAILURE(StartService(4));
  ASSERT_TRUE(service_->Create(Request("one")).ok());
  absl::StatusOr<std::string> id = service_->CheckWatch("missions/one", 0);
  ASSERT_TRUE(id.ok()) << id.status();
  EXPECT_EQ(*id, "one");
  const absl::Status negative = service_->CheckWatch("missions/one", -1).status();
  EXPECT_EQ(negative.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(negative.message(), HasSubstr("after_sequence must not be negative, got -1"));
  EXPECT_EQ(service_->CheckWatch("missions/two", 0).status().code(), absl::StatusCode::kNotFound);

  const absl::Status no_kind = service_->Artifact("missions/one", v1::ARTIFACT_KIND_UNSPECIFIED).status();
  EXPECT_EQ(no_kind.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(no_kind.message(), HasSubstr("is not an artifact kind"));
  EXPECT_EQ(service_->Artifact("missions/one", v1::CLOUD_PLY).status().code(), absl::StatusCode::kNotFound);

  absl::StatusOr<std::string> from_name = MissionIdFromName("reference_name", "missions/abc-1");
  ASSERT_TRUE(from_name.ok());
  EXPECT_EQ(*from_name, "abc-1");
  EXPECT_THAT(MissionIdFromName("reference_name", "abc").status().message(),
              HasSubstr("reference_name 'abc' must be missions/{mission_id}"));
}

TEST_F(MissionServiceTest, AfterStopAcceptingCreateAndImportAreUnavailableAndReadsGoOn) {
  ASSERT_NO_FATAL_FAILURE(StartService(4));
  ASSERT_TRUE(service_->Create(Request("before")).ok());
  service_->StopAccepting();
  EXPECT_EQ(service_->Create(Request("after")).status().code(), absl::StatusCode::kUnavailable);
  v1::ImportMissionRequest import;
  import.set_mission_id("imported");
  EXPECT_EQ(service_->Import(import).status().code(), absl::StatusCode::kUnavailable);
  EXPECT_TRUE(service_->Get("missions/before").ok());
  EXPECT_EQ(Stored(), 1);
}

}  // namespace
}  // namespace uavrecon::server
