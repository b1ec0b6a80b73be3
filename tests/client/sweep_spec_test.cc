// Sweep files: expansion (cases x grid, trial-major indices, seeds, labels, ids) and every
// mistake named with the file and the field.
#include "client/sweep_spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace uavrecon::client {
namespace {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

fs::path WriteSweep(const std::string& name, const std::string& json) {
  const fs::path dir = fs::path(::testing::TempDir()) / "sweep_spec_test";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << json;
  return path;
}

TEST(SweepSpecTest, CasesTimesGridTrialMajor) {
  const fs::path path = WriteSweep("ok.json", R"({
    "name": "s1", "trials": 2, "first_seed": 7,
    "base_spec": {"camera": {"width_px": 320, "height_px": 240}},
    "cases": [{"name": "a", "set": {"planner.nop_threshold": 15}}, {"name": "b", "set": {"planner.strategy": "HELIX"}}],
    "grid": {"planner.voxel_resolution_m": [0.4, 0.6], "planner.angular_velocity_rad_s": [0.1, 0.2, 0.3]},
    "icp_reference": "b,voxel_resolution_m=0.4,angular_velocity_rad_s=0.1"})");
  absl::StatusOr<Sweep> sweep = LoadSweep(path.string());
  ASSERT_TRUE(sweep.ok()) << sweep.status();
  ASSERT_EQ(sweep->points.size(), 12u);  // 2 cases x 2 x 3
  EXPECT_EQ(sweep->points[0], "a,voxel_resolution_m=0.4,angular_velocity_rad_s=0.1");
  EXPECT_EQ(sweep->points[1], "a,voxel_resolution_m=0.4,angular_velocity_rad_s=0.2");
  EXPECT_EQ(sweep->points[3], "a,voxel_resolution_m=0.6,angular_velocity_rad_s=0.1");
  ASSERT_EQ(sweep->missions.size(), 24u);
  const SweepMission& first = sweep->missions[0];
  EXPECT_EQ(first.mission_id, "s1-000");
  EXPECT_EQ(first.trial, 0);
  EXPECT_EQ(first.spec.seed(), 7u);
  EXPECT_EQ(first.spec.camera().width_px(), 320);  // from base_spec
  EXPECT_EQ(first.spec.planner().nop_threshold(), 15);
  EXPECT_DOUBLE_EQ(first.spec.planner().voxel_resolution_m(), 0.4);
  EXPECT_DOUBLE_EQ(first.spec.planner().angular_velocity_rad_s(), 0.1);
  const SweepMission& m = sweep->missions[13];  // trial 1, point 1
  EXPECT_EQ(m.trial, 1);
  EXPECT_EQ(m.point, sweep->points[1]);
  EXPECT_EQ(m.spec.seed(), 8u);
  EXPECT_EQ(m.mission_id, "s1-013");
  EXPECT_EQ(m.labels.at("sweep"), "s1");
  EXPECT_EQ(m.labels.at("sweep_index"), "13");
  EXPECT_EQ(m.labels.at("sweep_trial"), "1");
  EXPECT_EQ(m.labels.at("sweep_point"), m.point);
  EXPECT_EQ(m.labels.at("sweep_icp_reference"), sweep->icp_reference);
  EXPECT_EQ(sweep->missions[6].spec.planner().strategy(), v1::HELIX);
  EXPECT_EQ(sweep->missions[0].spec.planner().strategy(), v1::DENSITY_NBV);
}

TEST(SweepSpecTest, MoreTrialsKeepEarlierIdsAndAnotherIdRenames) {
  const fs::path path = WriteSweep("trials.json", R"({"name": "s2", "trials": 1,
    "grid": {"planner.nop_threshold": [5, 10, 15]}})");
  absl::StatusOr<Sweep> one = LoadSweep(path.string());
  SweepLoadOptions three_trials;
  three_trials.trials = 3;
  absl::StatusOr<Sweep> three = LoadSweep(path.string(), three_trials);
  ASSERT_TRUE(one.ok() && three.ok());
  ASSERT_EQ(three->missions.size(), 9u);
  for (size_t i = 0; i < one->missions.size(); ++i) {
    EXPECT_EQ(one->missions[i].mission_id, three->missions[i].mission_id);
    EXPECT_EQ(one->missions[i].spec.SerializeAsString(), three->missions[i].spec.SerializeAsString());
  }
  SweepLoadOptions other_id;
  other_id.sweep_id = "other-7";
  absl::StatusOr<Sweep> renamed = LoadSweep(path.string(), other_id);
  ASSERT_TRUE(renamed.ok());
  EXPECT_EQ(renamed->missions[2].mission_id, "other-7-002");
  EXPECT_EQ(renamed->missions[2].labels.at("sweep"), "other-7");
  other_id.sweep_id = "Bad_Id";
  EXPECT_EQ(LoadSweep(path.string(), other_id).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(SweepSpecTest, NoCasesNoGridIsOnePoint) {
  absl::StatusOr<Sweep> sweep = LoadSweep(WriteSweep("one.json", R"({"name": "s3", "trials": 2})").string());
  ASSERT_TRUE(sweep.ok()) << sweep.status();
  EXPECT_EQ(sweep->points, std::vector<std::string>{"base"});
  EXPECT_EQ(sweep->missions.size(), 2u);
}

TEST(SweepSpecTest, BaseSpecFileRelativeToTheSweep) {
  WriteSweep("base.json", R"({"camera": {"width_px": 256, "height_px": 192}})");
  absl::StatusOr<Sweep> sweep = LoadSweep(WriteSweep("with-base.json", R"({"name": "s4", "base_spec": "base.json"})").string());
  ASSERT_TRUE(sweep.ok()) << sweep.status();
  EXPECT_EQ(sweep->missions[0].spec.camera().width_px(), 256);
  const absl::Status missing = LoadSweep(WriteSweep("no-base.json", R"({"name": "s5", "base_spec": "absent.json"})").string()).status();
  EXPECT_EQ(missing.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(missing.message(), HasSubstr("base_spec"));
}

TEST(SweepSpecTest, MistakesNameTheFileAndTheField) {
  struct Case {
    const char* json;
    std::vector<std::string> words;
  };
  const Case cases[] = {
      {R"({"name": "x", "trails": 3})", {"bad.json", "unknown field 'trails'"}},
      {R"({"trials": 3})", {"name"}},
      {R"({"name": "Not OK"})", {"Not OK", "a-z"}},
      {R"({"name": "x", "trials": 0})", {"trials", "0"}},
      {R"({"name": "x", "trials": 2.5})", {"trials", "2.5"}},
      {R"({"name": "x", "grid": {"planner.voxel_resolutin_m": [0.2]}})", {"grid", "'planner.voxel_resolutin_m' is not a spec field"}},
      {R"({"name": "x", "grid": {"planner.voxel_resolution_m": []}})", {"grid.planner.voxel_resolution_m", "non-empty"}},
      {R"({"name": "x", "cases": [{"name": "a", "set": {"planner": 3}}]})", {"point 'a'"}},
      {R"({"name": "x", "cases": [{"name": "a", "set": {"nope.x": 3}}]})", {"cases[0].set", "'nope.x'"}},
      {R"({"name": "x", "cases": [{"name": "a"}, {"name": "a"}]})", {"cases[1].name", "twice"}},
      {R"({"name": "x", "cases": [{"set": {}}]})", {"cases[0].name"}},
      {R"({"name": "x", "cases": [{"name": "a", "sett": {}}]})", {"cases[0]", "'sett'"}},
      {R"({"name": "x", "grid": {"planner.voxel_resolution_m": [-0.4]}})",
       {"point 'voxel_resolution_m=-0.4'", "planner.voxel_resolution_m"}},
      {R"({"name": "x", "grid": {"planner.voxel_resolution_m": ["big"]}})", {"voxel_resolution_m"}},
      {R"({"name": "x", "icp_reference": "helix"})", {"icp_reference", "helix", "base"}},
      {R"({"name": "x", "base_spec": 7})", {"base_spec"}},
      {R"({"name": "x", "base_spec": {"planner": {"voxel_resolution": 1}}})", {"base_spec", "voxel_resolution"}},
      {R"([1, 2])", {"top level"}},
      {R"({"name": "x",)", {"not valid JSON"}},
  };
  for (const Case& c : cases) {
    const absl::Status status = LoadSweep(WriteSweep("bad.json", c.json).string()).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.json << "\n" << status;
    for (const std::string& word : c.words) EXPECT_THAT(status.message(), HasSubstr(word)) << c.json;
  }
  EXPECT_EQ(LoadSweep("/no/such/sweep.json").status().code(), absl::StatusCode::kNotFound);
}

TEST(SweepSpecTest, TheShippedSweepsLoad) {
  for (const char* name : {"thesis-table-5-6.json", "planner-comparison.json"}) {
    absl::StatusOr<Sweep> sweep = LoadSweep((fs::path(UAVRECON_SOURCE_DIR) / "deploy/sweeps" / name).string());
    ASSERT_TRUE(sweep.ok()) << name << ": " << sweep.status();
  }
  absl::StatusOr<Sweep> thesis = LoadSweep((fs::path(UAVRECON_SOURCE_DIR) / "deploy/sweeps/thesis-table-5-6.json").string());
  ASSERT_EQ(thesis->points.size(), 10u);  // Table 5.6's 9 cases and the helix reference
  EXPECT_EQ(thesis->missions.size(), 50u);
  // Case 1: NoP 15, 0.2 m voxels, NBVs not moved, no pitch; case 9: NoP 5, 0.4 m, +0.5 m, +10 deg.
  EXPECT_EQ(thesis->missions[0].spec.planner().nop_threshold(), 15);
  EXPECT_DOUBLE_EQ(thesis->missions[0].spec.planner().voxel_resolution_m(), 0.2);
  EXPECT_DOUBLE_EQ(thesis->missions[0].spec.planner().nbv_z_offset_m(), 0);
  EXPECT_EQ(thesis->missions[8].spec.planner().nop_threshold(), 5);
  EXPECT_DOUBLE_EQ(thesis->missions[8].spec.planner().nbv_z_offset_m(), 0.5);
  EXPECT_DOUBLE_EQ(thesis->missions[8].spec.planner().nbv_pitch_deg(), 10);
  EXPECT_EQ(thesis->missions[9].spec.planner().strategy(), v1::HELIX);
}

}  // namespace
}  // namespace uavrecon::client
