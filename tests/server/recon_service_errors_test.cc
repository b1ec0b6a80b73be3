// Bad input, path escapes, health checking and reflection: each refusal has the right status
// code and a message naming the problem, and the server keeps serving.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <grpcpp/generic/generic_stub.h>
#include <sys/stat.h>

#include <fstream>
#include <future>

#include "absl/strings/str_cat.h"
#include "sim/mission/result_files.h"
#include "tests/server/server_test_support.h"

namespace uavrecon::server {
namespace {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;
using testing::Deadline;
using testing::ShortSpec;

class ReconServiceErrorsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::FreshDir("");
    assets_ = dir_ / "assets";
    fs::create_directories(assets_);
    ServerOptions options;
    options.data_dir = dir_ / "data";
    options.workers = 1;
    options.assets_dir = assets_;
    options.limits.max_upload_bytes = 4096;
    running_ = testing::StartServer(options);
    ASSERT_NE(running_.stub, nullptr);
  }
  grpc::Status CreateRequest(const v1::CreateMissionRequest& request) {
    v1::Mission mission;
    return running_.stub->CreateMission(Deadline().get(), request, &mission);
  }
  grpc::Status CreateSpec(const v1::MissionSpec& spec) {
    v1::CreateMissionRequest request;
    *request.mutable_mission()->mutable_spec() = spec;
    return CreateRequest(request);
  }
  void ExpectStillServing() {
    v1::ListMissionsRequest request;
    v1::ListMissionsResponse response;
    EXPECT_TRUE(running_.stub->ListMissions(Deadline().get(), request, &response).ok());
  }
  static v1::MissionSpec MeshSpecAt(const std::string& path) {
    v1::MissionSpec spec = ShortSpec();
    spec.mutable_scene()->mutable_object()->set_shape(v1::MESH);
    spec.mutable_scene()->mutable_object()->mutable_mesh()->set_path(path);
    return spec;
  }

  fs::path dir_, assets_;
  testing::RunningServer running_;
};

TEST_F(ReconServiceErrorsTest, MalformedSpecsNameEveryProblem) {
  v1::MissionSpec spec = ShortSpec();
  spec.mutable_planner()->set_voxel_resolution_m(-0.4);
  spec.mutable_camera()->set_width_px(0);
  const grpc::Status status = CreateSpec(spec);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("planner.voxel_resolution_m"));
  EXPECT_THAT(status.error_message(), HasSubstr("camera.width_px"));

  v1::CreateMissionRequest empty;
  const grpc::Status no_spec = CreateRequest(empty);
  EXPECT_EQ(no_spec.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(no_spec.error_message(), HasSubstr("mission.spec"));

  v1::CreateMissionRequest bad_id;
  *bad_id.mutable_mission()->mutable_spec() = ShortSpec();
  bad_id.set_mission_id("Not/OK");
  EXPECT_THAT(CreateRequest(bad_id).error_message(), HasSubstr("Not/OK"));
  (*bad_id.mutable_mission()->mutable_labels())["Bad Key"] = "x";
  bad_id.set_mission_id("");
  EXPECT_EQ(CreateRequest(bad_id).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  ExpectStillServing();
}

TEST_F(ReconServiceErrorsTest, DuplicateIdsAndIdempotentRetries) {
  v1::CreateMissionRequest request;
  *request.mutable_mission()->mutable_spec() = ShortSpec(200.0);
  request.set_mission_id("same");
  request.set_request_id("retry-key");
  v1::Mission first, second;
  ASSERT_TRUE(running_.stub->CreateMission(Deadline().get(), request, &first).ok());
  // The same request again (a client retry) returns the same mission.
  ASSERT_TRUE(running_.stub->CreateMission(Deadline().get(), request, &second).ok());
  EXPECT_EQ(second.name(), first.name());
  request.set_request_id("");
  const grpc::Status duplicate = CreateRequest(request);
  EXPECT_EQ(duplicate.error_code(), grpc::StatusCode::ALREADY_EXISTS);
  EXPECT_THAT(duplicate.error_message(), HasSubstr("same"));
  v1::CancelMissionRequest cancel;
  cancel.set_name("missions/same");
  EXPECT_TRUE(running_.stub->CancelMission(Deadline().get(), cancel, &first).ok());
}

TEST_F(ReconServiceErrorsTest, UnknownAndMalformedNames) {
  v1::Mission mission;
  v1::GetMissionRequest get;
  get.set_name("missions/nope");
  grpc::Status status = running_.stub->GetMission(Deadline().get(), get, &mission);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(status.error_message(), HasSubstr("nope"));
  get.set_name("nope");
  status = running_.stub->GetMission(Deadline().get(), get, &mission);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("missions/{mission_id}"));

  v1::CancelMissionRequest cancel;
  cancel.set_name("missions/nope");
  EXPECT_EQ(running_.stub->CancelMission(Deadline().get(), cancel, &mission).error_code(), grpc::StatusCode::NOT_FOUND);
  v1::DeleteMissionRequest remove;
  remove.set_name("missions/nope");
  v1::DeleteMissionResponse removed;
  EXPECT_EQ(running_.stub->DeleteMission(Deadline().get(), remove, &removed).error_code(), grpc::StatusCode::NOT_FOUND);
  grpc::Status watch_status;
  testing::WatchAll(*running_.stub, "missions/nope", &watch_status);
  EXPECT_EQ(watch_status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(testing::Fetch(*running_.stub, "missions/nope", v1::CLOUD_PLY).status.error_code(),
            grpc::StatusCode::NOT_FOUND);
  v1::CompareMissionsRequest compare;
  compare.set_name("missions/nope");
  compare.set_reference_name("missions/nope2");
  v1::CompareMissionsResponse comparison;
  EXPECT_EQ(running_.stub->CompareMissions(Deadline().get(), compare, &comparison).error_code(),
            grpc::StatusCode::NOT_FOUND);
  ExpectStillServing();
}

TEST_F(ReconServiceErrorsTest, BadPagingAndFilters) {
  v1::ListMissionsRequest request;
  v1::ListMissionsResponse response;
  request.set_page_size(-1);
  grpc::Status status = running_.stub->ListMissions(Deadline().get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("page_size"));
  request.set_page_size(10);
  request.set_page_token("definitely-not-a-token");
  status = running_.stub->ListMissions(Deadline().get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("page_token"));
  request.set_page_token("");
  request.set_filter("colour=blue");
  status = running_.stub->ListMissions(Deadline().get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("colour"));
  ExpectStillServing();
}

TEST_F(ReconServiceErrorsTest, OversizeAndMisnamedUploads) {
  v1::CreateMissionRequest request;
  *request.mutable_mission()->mutable_spec() = ShortSpec();
  auto* upload = request.add_assets();
  upload->set_name("big.png");
  upload->set_content(std::string(5000, 'x'));
  grpc::Status status = CreateRequest(request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("4096"));
  upload->set_content("x");
  upload->set_name("../escape.png");
  status = CreateRequest(request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("assets[0].name"));
  // Far above gRPC's own receive limit: refused by the transport, and the server goes on.
  upload->set_name("huge.png");
  upload->set_content(std::string(8 << 20, 'y'));
  EXPECT_EQ(CreateRequest(request).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  ExpectStillServing();
}

TEST_F(ReconServiceErrorsTest, FilesOutsideTheAssetsFolderAreRefused) {
  // An absolute path, a path with '..', and a symlink leading out.
  grpc::Status status = CreateSpec(MeshSpecAt("/etc/passwd"));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("scene.object.mesh.path"));
  EXPECT_THAT(status.error_message(), HasSubstr("absolute"));
  status = CreateSpec(MeshSpecAt("../x.obj"));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr(".."));
  fs::create_symlink("/etc/passwd", assets_ / "passwd.obj");
  status = CreateSpec(MeshSpecAt("passwd.obj"));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("leads out"));
  v1::MissionSpec texture = ShortSpec();
  texture.mutable_scene()->mutable_texture()->set_kind(v1::IMAGE);
  texture.mutable_scene()->mutable_texture()->set_image_path("/etc/hostname");
  status = CreateSpec(texture);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("scene.texture.image_path"));

  // Nothing outside is opened: a FIFO outside, reached by a symlink, would block an open()
  // forever (no writer); the refusal arrives well within the deadline instead.
  const fs::path fifo = dir_ / "trap.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_symlink(fifo, assets_ / "trap.obj");
  status = CreateSpec(MeshSpecAt("trap.obj"));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("leads out"));
  // Even inside the assets folder, only regular files are read.
  ASSERT_EQ(::mkfifo((assets_ / "inside.fifo").c_str(), 0600), 0);
  status = CreateSpec(MeshSpecAt("inside.fifo"));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("regular file"));
  ExpectStillServing();
}

TEST_F(ReconServiceErrorsTest, UnknownArtifactKindAndMissingArtifacts) {
  v1::Mission mission;
  ASSERT_TRUE(testing::Create(*running_.stub, ShortSpec(100.0), &mission, "kinds").ok());
  EXPECT_EQ(testing::Fetch(*running_.stub, "missions/kinds", v1::ARTIFACT_KIND_UNSPECIFIED).status.error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  // Nothing is stored before the mission ends (it is queued or flying its 100 s now).
  EXPECT_EQ(testing::Fetch(*running_.stub, "missions/kinds", v1::CLOUD_PLY).status.error_code(),
            grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(testing::Fetch(*running_.stub, "missions/kinds", v1::SUMMARY_JSON).status.error_code(),
            grpc::StatusCode::NOT_FOUND);
  v1::CancelMissionRequest cancel;
  cancel.set_name("missions/kinds");
  ASSERT_TRUE(running_.stub->CancelMission(Deadline().get(), cancel, &mission).ok());
  testing::WaitForEnd(*running_.stub, "missions/kinds");
  v1::CompareMissionsRequest compare;
  compare.set_name("missions/kinds");
  compare.set_reference_name("missions/kinds");
  compare.set_max_correspondence_m(-1);
  v1::CompareMissionsResponse comparison;
  const grpc::Status status = running_.stub->CompareMissions(Deadline().get(), compare, &comparison);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("max_correspondence_m"));
}

// ImportMission: a good import lands as an ended mission with its files; every malformed one
// is INVALID_ARGUMENT naming the problem, a taken id ALREADY_EXISTS, and nothing half-stored.
TEST_F(ReconServiceErrorsTest, ImportMissionStoresResultsAndRefusesBadOnes) {
  mission::MissionResult result;
  result.summary.set_termination_reason(v1::POINTS_SATURATED);
  result.summary.set_sim_time_s(30);
  result.summary.set_map_points(2);
  result.cloud = {{Eigen::Vector3f(1, 0, 0), 2}, {Eigen::Vector3f(0, 1, 0), 3}};
  v1::ImportMissionRequest good;
  good.set_mission_id("imported-one");
  (*good.mutable_labels())["sweep"] = "s1";
  *good.mutable_spec() = ShortSpec();
  auto* summary = good.add_artifacts();
  summary->set_kind(v1::SUMMARY_JSON);
  absl::StatusOr<std::string> summary_json = mission::SummaryJsonBytes(result.summary);
  ASSERT_TRUE(summary_json.ok()) << summary_json.status();
  summary->set_content(*summary_json);
  auto* cloud = good.add_artifacts();
  cloud->set_kind(v1::CLOUD_PLY);
  cloud->set_content(mission::PlyBytes(result.cloud));
  auto import = [&](const v1::ImportMissionRequest& request) {
    v1::Mission mission;
    return running_.stub->ImportMission(Deadline().get(), request, &mission);
  };
  ASSERT_TRUE(import(good).ok());
  v1::GetMissionRequest get;
  get.set_name("missions/imported-one");
  v1::Mission stored;
  ASSERT_TRUE(running_.stub->GetMission(Deadline().get(), get, &stored).ok());
  EXPECT_EQ(stored.state(), v1::Mission::SUCCEEDED);
  EXPECT_EQ(stored.labels().at("sweep"), "s1");
  EXPECT_EQ(stored.summary().map_points(), 2);
  EXPECT_EQ(stored.spec().display_name(), "short test mission");
  EXPECT_EQ(import(good).error_code(), grpc::StatusCode::ALREADY_EXISTS);

  auto expect_refused = [&](v1::ImportMissionRequest request, const std::string& id, const std::string& words) {
    request.set_mission_id(id);
    const grpc::Status status = import(request);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << id;
    EXPECT_THAT(status.error_message(), HasSubstr(words)) << id;
    if (id.empty()) return;
    get.set_name("missions/" + id);
    EXPECT_EQ(running_.stub->GetMission(Deadline().get(), get, &stored).error_code(), grpc::StatusCode::NOT_FOUND) << id;
  };
  v1::ImportMissionRequest no_cloud = good;
  no_cloud.mutable_artifacts()->RemoveLast();
  expect_refused(no_cloud, "no-cloud", "CLOUD_PLY");
  v1::ImportMissionRequest twice = good;
  *twice.add_artifacts() = good.artifacts(1);
  expect_refused(twice, "twice", "more than once");
  v1::ImportMissionRequest broken_ply = good;
  broken_ply.mutable_artifacts(1)->set_content("ply\nformat nonsense\n");
  expect_refused(broken_ply, "broken-ply", "cloud.ply");
  v1::ImportMissionRequest broken_summary = good;
  broken_summary.mutable_artifacts(0)->set_content("{\"map_points\": \"many\"}");
  expect_refused(broken_summary, "broken-summary", "summary.json");
  v1::ImportMissionRequest bad_spec = good;
  bad_spec.mutable_spec()->mutable_planner()->set_voxel_resolution_m(-1);
  expect_refused(bad_spec, "bad-spec", "planner.voxel_resolution_m");
  v1::ImportMissionRequest bad_label = good;
  (*bad_label.mutable_labels())["Bad Key"] = "x";
  expect_refused(bad_label, "bad-label", "Bad Key");
  v1::ImportMissionRequest too_big = good;
  too_big.add_artifacts()->set_kind(v1::METRICS_CSV);
  too_big.mutable_artifacts(2)->set_content(std::string(5000, 'x'));  // the fixture's cap is 4096
  expect_refused(too_big, "too-big", "limit");
  v1::ImportMissionRequest bad_kind = good;
  bad_kind.mutable_artifacts(0)->set_kind(static_cast<v1::ArtifactKind>(99));
  expect_refused(bad_kind, "bad-kind", "99");
  expect_refused(good, "", "mission_id");
  ExpectStillServing();
}

// grpc.health.v1.Health/Check with the empty service name: HealthCheckRequest{} is zero bytes;
// the reply HealthCheckResponse{status: SERVING (1)} is the two bytes 08 01.
TEST_F(ReconServiceErrorsTest, HealthCheckAnswersServing) {
  grpc::GenericStub generic(running_.channel);
  grpc::ByteBuffer request, response;
  grpc::Slice empty;
  request = grpc::ByteBuffer(&empty, 1);
  std::promise<grpc::Status> done;
  auto context = Deadline();
  generic.UnaryCall(context.get(), "/grpc.health.v1.Health/Check", grpc::StubOptions(), &request, &response,
                    [&done](grpc::Status s) { done.set_value(s); });
  const grpc::Status status = done.get_future().get();
  ASSERT_TRUE(status.ok()) << status.error_message();
  std::vector<grpc::Slice> slices;
  ASSERT_TRUE(response.Dump(&slices).ok());
  std::string bytes;
  for (const auto& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  EXPECT_EQ(bytes, std::string("\x08\x01", 2));
}

// grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo with list_services (field 7,
// empty string: bytes 3a 00): the reply names our service.
TEST_F(ReconServiceErrorsTest, ReflectionListsTheService) {
  grpc::GenericStub generic(running_.channel);
  grpc::CompletionQueue queue;
  auto context = Deadline();
  void* tag = nullptr;
  bool ok = false;
  auto call = generic.PrepareCall(context.get(), "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &queue);
  call->StartCall(reinterpret_cast<void*>(1));
  ASSERT_TRUE(queue.Next(&tag, &ok) && ok);
  grpc::Slice slice(std::string("\x3a\x00", 2));
  grpc::ByteBuffer request(&slice, 1);
  call->Write(request, reinterpret_cast<void*>(2));
  ASSERT_TRUE(queue.Next(&tag, &ok) && ok);
  grpc::ByteBuffer response;
  call->Read(&response, reinterpret_cast<void*>(3));
  ASSERT_TRUE(queue.Next(&tag, &ok));
  ASSERT_TRUE(ok) << "no reflection reply";
  std::vector<grpc::Slice> slices;
  ASSERT_TRUE(response.Dump(&slices).ok());
  std::string bytes;
  for (const auto& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  EXPECT_THAT(bytes, HasSubstr("uavrecon.v1.ReconService"));
  context->TryCancel();
  grpc::Status status;
  call->Finish(&status, reinterpret_cast<void*>(4));
  queue.Next(&tag, &ok);
  queue.Shutdown();
  while (queue.Next(&tag, &ok)) {
  }
}

}  // namespace
}  // namespace uavrecon::server
