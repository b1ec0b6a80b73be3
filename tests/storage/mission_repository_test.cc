#include "storage/mission_repository.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "absl/strings/str_cat.h"
#include "storage/artifact_files.h"

namespace uavrecon::storage {
namespace {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

class MissionRepositoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           absl::StrCat("repo_", ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    Reopen();
  }
  void Reopen() {
    repository_.reset();
    auto repository = MissionRepository::Open(dir_);
    ASSERT_TRUE(repository.ok()) << repository.status();
    repository_ = std::move(*repository);
  }
  static v1::Mission MissionNamed(const std::string& display_name, std::map<std::string, std::string> labels = {}) {
    v1::Mission mission;
    mission.mutable_spec()->set_display_name(display_name);
    mission.mutable_spec()->set_seed(7);
    for (const auto& [k, v] : labels) (*mission.mutable_labels())[k] = v;
    return mission;
  }
  static v1::MissionEvent Event(int64_t sequence) {
    v1::MissionEvent event;
    event.set_sequence(sequence);
    event.set_sim_time_s(static_cast<double>(sequence));
    event.mutable_log()->set_text(absl::StrCat("event ", sequence));
    return event;
  }
  std::string CreateRunning(const std::string& id) {
    auto created = repository_->CreateMission(MissionNamed(id), id, "");
    EXPECT_TRUE(created.ok()) << created.status();
    EXPECT_TRUE(repository_->StartAttempt(id).ok());
    return id;
  }

  fs::path dir_;
  std::unique_ptr<MissionRepository> repository_;
};

TEST_F(MissionRepositoryTest, CreateGetRoundTripsSpecLabelsAndTimes) {
  auto created = repository_->CreateMission(MissionNamed("one", {{"sweep", "s1"}}), "alpha-1", "");
  ASSERT_TRUE(created.ok()) << created.status();
  EXPECT_TRUE(created->created);
  auto got = repository_->GetMission("alpha-1");
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(got->name(), "missions/alpha-1");
  EXPECT_EQ(got->state(), v1::Mission::PENDING);
  EXPECT_EQ(got->spec().display_name(), "one");
  EXPECT_EQ(got->labels().at("sweep"), "s1");
  EXPECT_GT(got->create_time().seconds(), 1700000000);
  EXPECT_FALSE(got->has_start_time());
  EXPECT_EQ(got->attempt_count(), 0);
}

TEST_F(MissionRepositoryTest, GeneratedIdsAreValidAndDistinct) {
  std::set<std::string> names;
  for (int i = 0; i < 20; ++i) {
    auto created = repository_->CreateMission(MissionNamed("x"), "", "");
    ASSERT_TRUE(created.ok());
    const std::string id = created->mission.name().substr(std::string("missions/").size());
    EXPECT_TRUE(ValidateMissionId(id).ok()) << id;
    names.insert(id);
  }
  EXPECT_EQ(names.size(), 20u);
}

TEST_F(MissionRepositoryTest, DuplicateIdIsAlreadyExistsAndRequestIdIsIdempotent) {
  ASSERT_TRUE(repository_->CreateMission(MissionNamed("a"), "dup", "req-1").ok());
  EXPECT_EQ(repository_->CreateMission(MissionNamed("b"), "dup", "").status().code(), absl::StatusCode::kAlreadyExists);
  auto retry = repository_->CreateMission(MissionNamed("a"), "", "req-1");
  ASSERT_TRUE(retry.ok());
  EXPECT_FALSE(retry->created);
  EXPECT_EQ(retry->mission.name(), "missions/dup");
}

TEST_F(MissionRepositoryTest, MalformedIdsAndUnknownIdsAreNamed) {
  for (const char* id : {"Upper", "-lead", "has space", "a/b"}) {
    auto status = repository_->CreateMission(MissionNamed("a"), id, "").status();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << id;
    EXPECT_THAT(status.message(), HasSubstr(id));
  }
  EXPECT_EQ(repository_->CreateMission(MissionNamed("a"), std::string(64, 'a'), "").status().code(),
            absl::StatusCode::kInvalidArgument);
  auto missing = repository_->GetMission("nope");
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(missing.status().message(), HasSubstr("nope"));
  EXPECT_EQ(repository_->DeleteMission("nope").code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(repository_->ListEvents("nope", 0, 10).status().code(), absl::StatusCode::kNotFound);
}

TEST_F(MissionRepositoryTest, ListPagesNewestFirstWithFilters) {
  for (int i = 0; i < 25; ++i) {
    ASSERT_TRUE(repository_->CreateMission(MissionNamed("m", {{"parity", i % 2 ? "odd" : "even"}}),
                                           absl::StrCat("m", i), "").ok());
  }
  std::vector<std::string> seen;
  std::string token;
  int pages = 0;
  do {
    auto page = repository_->ListMissions(10, token, "");
    ASSERT_TRUE(page.ok()) << page.status();
    for (const auto& m : page->missions) seen.push_back(m.name());
    token = page->next_page_token;
    ++pages;
  } while (!token.empty());
  EXPECT_EQ(pages, 3);
  ASSERT_EQ(seen.size(), 25u);
  EXPECT_EQ(seen.front(), "missions/m24");
  EXPECT_EQ(seen.back(), "missions/m0");

  auto odd = repository_->ListMissions(100, "", "labels.parity=odd AND state=PENDING");
  ASSERT_TRUE(odd.ok());
  EXPECT_EQ(odd->missions.size(), 12u);
  EXPECT_TRUE(odd->next_page_token.empty());
  auto running = repository_->ListMissions(100, "", "state=RUNNING");
  ASSERT_TRUE(running.ok());
  EXPECT_TRUE(running->missions.empty());
  EXPECT_EQ(repository_->ListMissions(0, "", "").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(repository_->ListMissions(10, "garbage", "").status().code(), absl::StatusCode::kInvalidArgument);
}

TEST_F(MissionRepositoryTest, EventsAppendInOrderAndEndedMissionsRefuseMore) {
  const std::string id = CreateRunning("ev");
  std::vector<v1::MissionEvent> events = {Event(1), Event(2), Event(3)};
  ASSERT_TRUE(repository_->AppendEvents(id, events).ok());
  std::vector<v1::MissionEvent> again = {Event(3)};
  EXPECT_EQ(repository_->AppendEvents(id, again).code(), absl::StatusCode::kInvalidArgument);
  auto after_one = repository_->ListEvents(id, 1, 100);
  ASSERT_TRUE(after_one.ok());
  ASSERT_EQ(after_one->size(), 2u);
  EXPECT_EQ((*after_one)[0].sequence(), 2);
  EXPECT_EQ((*after_one)[1].log().text(), "event 3");

  v1::MissionSummary summary;
  summary.set_map_points(123);
  std::vector<ArtifactContent> artifacts = {{v1::CLOUD_PLY, "ply bytes"}, {v1::METRICS_CSV, "a,b\n"}};
  std::vector<v1::MissionEvent> last = {Event(4)};
  auto finished = repository_->FinishMission(id, v1::Mission::SUCCEEDED, "", &summary, artifacts, last);
  ASSERT_TRUE(finished.ok()) << finished.status();
  EXPECT_EQ(finished->state(), v1::Mission::SUCCEEDED);
  EXPECT_EQ(finished->summary().map_points(), 123);
  EXPECT_TRUE(finished->has_end_time());
  EXPECT_EQ(repository_->ListEvents(id, 0, 100)->size(), 4u);
  std::vector<v1::MissionEvent> late = {Event(5)};
  EXPECT_EQ(repository_->AppendEvents(id, late).code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(repository_->FinishMission(id, v1::Mission::FAILED, "x", nullptr, {}, {}).status().code(),
            absl::StatusCode::kFailedPrecondition);

  auto cloud = repository_->GetArtifact(id, v1::CLOUD_PLY);
  ASSERT_TRUE(cloud.ok());
  EXPECT_EQ(cloud->size_bytes, 9);
  EXPECT_EQ(cloud->sha256, Sha256Hex("ply bytes"));
  EXPECT_EQ(*Sha256OfFile(cloud->path), cloud->sha256);
  EXPECT_EQ(repository_->GetArtifact(id, v1::NBVS_CSV).status().code(), absl::StatusCode::kNotFound);
}

TEST_F(MissionRepositoryTest, DeleteRefusesUnfinishedAndRemovesFiles) {
  const std::string id = CreateRunning("del");
  EXPECT_EQ(repository_->DeleteMission(id).code(), absl::StatusCode::kFailedPrecondition);
  std::vector<ArtifactContent> artifacts = {{v1::CLOUD_PLY, "ply"}};
  ASSERT_TRUE(repository_->FinishMission(id, v1::Mission::CANCELLED, "", nullptr, artifacts, {}).ok());
  const fs::path cloud = repository_->GetArtifact(id, v1::CLOUD_PLY)->path;
  ASSERT_TRUE(fs::exists(cloud));
  ASSERT_TRUE(repository_->DeleteMission(id).ok());
  EXPECT_FALSE(fs::exists(cloud));
  EXPECT_EQ(repository_->GetMission(id).status().code(), absl::StatusCode::kNotFound);
}

TEST_F(MissionRepositoryTest, UploadsAreStoredWithTheMission) {
  auto created = repository_->CreateMission(MissionNamed("u"), "up", "", {{"part.obj", "v 0 0 0\n"}});
  ASSERT_TRUE(created.ok());
  std::ifstream file(repository_->UploadDirectory("up") / "part.obj");
  std::string line;
  std::getline(file, line);
  EXPECT_EQ(line, "v 0 0 0");
}

TEST_F(MissionRepositoryTest, RestartRequeuesRunningAndNewAttemptClearsHistory) {
  const std::string id = CreateRunning("crash");
  std::vector<v1::MissionEvent> events = {Event(1), Event(2)};
  ASSERT_TRUE(repository_->AppendEvents(id, events).ok());
  ASSERT_TRUE(repository_->CreateMission(MissionNamed("later"), "later", "").ok());
  // Leftovers of an interrupted write and of a mission the database never recorded.
  fs::create_directories(dir_ / "artifacts" / id);
  std::ofstream(dir_ / "artifacts" / id / "cloud.ply.tmp") << "partial";
  fs::create_directories(dir_ / "artifacts" / "ghost");
  Reopen();
  EXPECT_FALSE(fs::exists(dir_ / "artifacts" / id / "cloud.ply.tmp"));
  EXPECT_FALSE(fs::exists(dir_ / "artifacts" / "ghost"));
  EXPECT_TRUE(repository_->CheckIntegrity().ok());

  auto pending = repository_->RecoverUnfinishedMissions();
  ASSERT_TRUE(pending.ok());
  EXPECT_EQ(*pending, (std::vector<std::string>{"crash", "later"}));
  EXPECT_EQ(repository_->GetMission(id)->state(), v1::Mission::PENDING);
  auto second = repository_->StartAttempt(id);
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(second->attempt_count(), 2);
  EXPECT_TRUE(repository_->ListEvents(id, 0, 100)->empty());
  EXPECT_EQ(repository_->StartAttempt(id).status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST_F(MissionRepositoryTest, ConcurrentWritersAndReadersAreSerialised) {
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([this, t] {
      const std::string id = absl::StrCat("c", t);
      CreateRunning(id);
      for (int i = 1; i <= 50; ++i) {
        std::vector<v1::MissionEvent> one = {Event(i)};
        EXPECT_TRUE(repository_->AppendEvents(id, one).ok());
        EXPECT_TRUE(repository_->GetMission(id).ok());
      }
    });
  }
  for (auto& thread : threads) thread.join();
  for (int t = 0; t < 4; ++t) EXPECT_EQ(repository_->ListEvents(absl::StrCat("c", t), 0, 1000)->size(), 50u);
}

TEST(MissionRepositoryOpenTest, NewerSchemaIsRefused) {
  const fs::path dir = fs::path(::testing::TempDir()) / "repo_newer_schema";
  fs::remove_all(dir);
  { ASSERT_TRUE(MissionRepository::Open(dir).ok()); }
  {
    auto db = SqliteDatabase::Open(dir / "uavrecon.db");
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE((*db)->Exec("PRAGMA user_version=99;").ok());
  }
  auto reopened = MissionRepository::Open(dir);
  EXPECT_EQ(reopened.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(reopened.status().message(), HasSubstr("99"));
}

TEST(MissionRepositoryOpenTest, NotADatabaseIsAClearError) {
  const fs::path dir = fs::path(::testing::TempDir()) / "repo_not_a_db";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "uavrecon.db") << std::string(4096, 'z');
  auto opened = MissionRepository::Open(dir);
  EXPECT_FALSE(opened.ok());
  EXPECT_THAT(opened.status().message(), HasSubstr("uavrecon.db"));
}

}  // namespace
}  // namespace uavrecon::storage
