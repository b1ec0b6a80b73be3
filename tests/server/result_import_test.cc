#include "server/result_import.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "sim/mission/result_files.h"
#include "sim/mission/result_folder.h"
#include "storage/artifact_files.h"
#include "tests/server/server_test_support.h"

namespace uavrecon::server {
namespace {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

// A small result folder as `uavrecon run` writes it.
fs::path WriteResult(const fs::path& dir, v1::TerminationReason reason) {
  mission::MissionResult result;
  result.summary.set_termination_reason(reason);
  result.summary.set_sim_time_s(12.5);
  result.summary.set_map_points(3);
  result.summary.set_message("ended");
  result.cloud = {{Eigen::Vector3f(1, 0, 0), 2}, {Eigen::Vector3f(0, 1, 0), 3}, {Eigen::Vector3f(0, 0, 1), 4}};
  EXPECT_TRUE(mission::WriteResultDirectory(dir, result).ok());
  return dir;
}

TEST(ResultImportTest, ImportsAnEndedMissionWithItsFiles) {
  const fs::path dir = testing::FreshDir("");
  auto repository = storage::MissionRepository::Open(dir / "data");
  ASSERT_TRUE(repository.ok());
  const fs::path result = WriteResult(dir / "Density NBV", v1::POINTS_SATURATED);
  auto name = ImportResultDirectory(**repository, result);
  ASSERT_TRUE(name.ok()) << name.status();
  EXPECT_EQ(*name, "missions/density-nbv");
  auto mission = (*repository)->GetMission("density-nbv");
  ASSERT_TRUE(mission.ok());
  EXPECT_EQ(mission->state(), v1::Mission::SUCCEEDED);
  EXPECT_EQ(mission->summary().map_points(), 3);
  EXPECT_THAT(mission->labels().at("imported_from"), HasSubstr("Density NBV"));
  auto cloud = (*repository)->GetArtifact("density-nbv", v1::CLOUD_PLY);
  ASSERT_TRUE(cloud.ok());
  EXPECT_EQ(*storage::Sha256OfFile(result / "cloud.ply"), cloud->sha256);
  auto events = (*repository)->ListEvents("density-nbv", 0, 10);
  ASSERT_EQ(events->size(), 1u);
  EXPECT_TRUE(events->front().has_completion());
  EXPECT_EQ(ImportResultDirectory(**repository, result).status().code(), absl::StatusCode::kAlreadyExists);
}

TEST(ResultImportTest, FailedMissionsStayFailedAndBadFoldersAreNamed) {
  const fs::path dir = testing::FreshDir("");
  auto repository = storage::MissionRepository::Open(dir / "data");
  ASSERT_TRUE(repository.ok());
  ASSERT_TRUE(ImportResultDirectory(**repository, WriteResult(dir / "crash", v1::COLLISION)).ok());
  EXPECT_EQ((*repository)->GetMission("crash")->state(), v1::Mission::FAILED);

  EXPECT_EQ(ImportResultDirectory(**repository, dir / "absent").status().code(), absl::StatusCode::kNotFound);
  const fs::path broken = WriteResult(dir / "broken", v1::PLANNER_DONE);
  std::ofstream(broken / "cloud.ply") << "not a ply";
  const absl::Status status = ImportResultDirectory(**repository, broken).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("cloud.ply"));
  EXPECT_EQ((*repository)->GetMission("broken").status().code(), absl::StatusCode::kNotFound);
}

TEST(ResultImportTest, LabelsJsonBecomesTheMissionsLabels) {
  const fs::path dir = testing::FreshDir("");
  auto repository = storage::MissionRepository::Open(dir / "data");
  ASSERT_TRUE(repository.ok());
  const fs::path result = WriteResult(dir / "sweep-a-000", v1::POINTS_SATURATED);
  ASSERT_TRUE(mission::WriteFileAtomically(result / "labels.json",
                                           mission::LabelsJsonBytes({{"sweep", "a"}, {"sweep_index", "0"}})).ok());
  ASSERT_TRUE(ImportResultDirectory(**repository, result).ok());
  auto mission = (*repository)->GetMission("sweep-a-000");
  ASSERT_TRUE(mission.ok());
  EXPECT_EQ(mission->labels().at("sweep"), "a");
  EXPECT_EQ(mission->labels().at("sweep_index"), "0");

  const fs::path bad = WriteResult(dir / "bad-labels", v1::POINTS_SATURATED);
  std::ofstream(bad / "labels.json") << R"({"sweep": 3})";
  const absl::Status status = ImportResultDirectory(**repository, bad).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("labels.json"));
  EXPECT_THAT(status.message(), HasSubstr("sweep"));
}

TEST(ResultImportTest, FolderNamesBecomeValidIds) {
  EXPECT_EQ(mission::MissionIdForResultFolder("out/helix/seed-1"), "seed-1");
  EXPECT_EQ(mission::MissionIdForResultFolder("build/demo/density-nbv/"), "density-nbv");
  EXPECT_EQ(mission::MissionIdForResultFolder("Run #3 (final)"), "run-3-final");
  EXPECT_TRUE(storage::ValidateMissionId(mission::MissionIdForResultFolder(std::string(100, 'x'))).ok());
}

}  // namespace
}  // namespace uavrecon::server
