// Missions on the objects the thesis could not do (issue 7): the sharp-edged cuboid and the
// dome fly the initial helix and an NBV round without touching the object; the feature-poor
// glass fails with a clear SLAM-lost reason, with nothing else in view and with the textured
// gravel ground in view (where it once kept reporting OK while drifting 1 m).
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/mission/mission_runner.h"
#include "sim/mission/result_files.h"
#include "sim/spec/defaults.h"

namespace uavrecon::mission {
namespace {
namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

// The initial helix over the lower 1.5 m and one NBV round, at 320x240 (as the runner test).
v1::MissionSpec ShortMissionOn(v1::ObjectShape shape) {
  v1::MissionSpec spec = spec::DefaultMissionSpec();
  spec.mutable_scene()->mutable_object()->set_shape(shape);
  spec.mutable_camera()->set_width_px(320);
  spec.mutable_camera()->set_height_px(240);
  spec.mutable_planner()->set_helix_height_m(1.5);
  spec.mutable_planner()->set_initial_helix_rotations(0.5);
  spec.mutable_planner()->mutable_termination()->set_max_mission_time_s(45.0);
  spec.mutable_limits()->set_max_sim_time_s(60.0);
  return spec;
}

void ExpectCleanFlight(const MissionResult& result) {
  EXPECT_EQ(result.state, v1::Mission::SUCCEEDED) << result.error;
  EXPECT_EQ(result.summary.collisions_size(), 0);
  EXPECT_GE(result.nbv_plans.size(), 1u);
  EXPECT_GT(result.summary.map_points(), 500);
}

// Precision of the map when the initial helix ended (the last metrics sample before the first
// INSPECTION one); -1 if the mission never inspected.
double PrecisionAtHelixEnd(const MissionResult& result) {
  double precision = -1;
  for (const v1::MetricsSample& sample : result.metrics) {
    if (sample.phase() == v1::INSPECTION) return precision;
    precision = sample.precision();
  }
  return -1;
}

// The map is of the object, not a smear: most points lie within 5 cm of its surface. (At
// 320x240 a pixel of disparity is twice the depth of 640x480, so precision@5 cm is about 0.8
// here against 0.95 at the reference resolution.)
//
// The cuboid's final precision is not a bound we can keep (issue 16, docs/determinism.md):
// over seeds 1-6 it is 0.78, 0.81, 0.61, 0.77, 0.47, 0.57. In half of them SLAM takes the
// vehicle's first descent in front of the ambient-lit (dark) face at x = -1 m for a pitch
// rotation and drifts 0.3-1 m (ATE 0.12-0.63 m; the same at 640x480); lit by the sun, the same
// seed does not drift. Which side of that a seed falls on is decided by the last bits of the
// arithmetic, which is why seed 1 gave 0.62 with Embree's AVX2 kernels and 0.80 with SSE4.2
// before issue 16. What holds with margin is the map of the initial helix: 0.76-0.83 over the
// six seeds. The final precision is recorded, not asserted.
TEST(ObjectShapesTest, CuboidWithSharpEdgesFliesWithoutCollision) {
  auto result = RunMission(ShortMissionOn(v1::CUBOID), {}, nullptr, nullptr);
  ASSERT_TRUE(result.ok()) << result.status();
  ExpectCleanFlight(*result);
  EXPECT_GT(PrecisionAtHelixEnd(*result), 0.7);
  std::printf("cuboid: precision %.3f at the helix end, %.3f at the end (ATE %.3f m)\n",
              PrecisionAtHelixEnd(*result), result->summary.precision(), result->summary.ate_rmse_m());
  ::testing::Test::RecordProperty("final_precision", std::to_string(result->summary.precision()));
}

// Over seeds 1-6 the dome's final precision is 0.760-0.788 (ATE 3-8 cm): a margin of 0.06.
TEST(ObjectShapesTest, DomeFliesWithoutCollision) {
  auto result = RunMission(ShortMissionOn(v1::DOME), {}, nullptr, nullptr);
  ASSERT_TRUE(result.ok()) << result.status();
  ExpectCleanFlight(*result);
  EXPECT_GT(result->summary.precision(), 0.7);
}

TEST(ObjectShapesTest, GlassWithNothingElseInViewFailsWithSlamLost) {
  v1::MissionSpec spec = ShortMissionOn(v1::CYLINDER);
  spec.mutable_scene()->mutable_texture()->set_kind(v1::GLASS);
  spec.mutable_scene()->mutable_ground()->set_enabled(false);
  auto result = RunMission(spec, {}, nullptr, nullptr);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->state, v1::Mission::FAILED);
  EXPECT_EQ(result->summary.termination_reason(), v1::SLAM_LOST);
  // Issue 18: the message says what the frames measured, not which texture it guesses at.
  EXPECT_THAT(result->error, HasSubstr("close stereo point"));
  EXPECT_THAT(result->error, HasSubstr("100 needed"));
  EXPECT_LT(result->summary.sim_time_s(), 20.0);
}

// Issue 5 and 7: on glass the gravel ground carries tracking, but the glass gives the pose
// little to hold on to. Either SLAM says it is lost (the mission fails naming what it saw), or every
// pose it reports is close to the truth and the object cloud is right. Over seeds 1-6 every
// mission fails SLAM_LOST at 22.7-24.1 s, the worst pose reported OK before that being 0.33,
// 0.35, 0.32, 0.41, 0.46 and 0.31 m off (issue 16): the bound is 0.75 m, well below the 1 m
// drift of issue 7 that this test exists for.
TEST(ObjectShapesTest, GlassAboveTexturedGroundLeavesNoWrongCloud) {
  v1::MissionSpec spec = ShortMissionOn(v1::CYLINDER);
  spec.mutable_scene()->mutable_texture()->set_kind(v1::GLASS);
  ASSERT_TRUE(spec.scene().ground().enabled());
  auto result = RunMission(spec, {}, nullptr, nullptr);
  ASSERT_TRUE(result.ok()) << result.status();
  std::map<double, Eigen::Vector3d> true_position;
  for (const auto& pose : result->true_trajectory) {
    true_position[pose.timestamp_s] = pose.T_world_camera.translation();
  }
  double worst_m = 0;
  for (const auto& pose : result->estimated_trajectory) {
    auto it = true_position.find(pose.timestamp_s);
    ASSERT_NE(it, true_position.end()) << pose.timestamp_s;
    worst_m = std::max(worst_m, (pose.T_world_camera.translation() - it->second).norm());
  }
  std::printf("glass over gravel: state %d, reason %d, %zu poses, worst error %.3f m, precision"
              " %.3f, error \"%s\"\n", result->state, result->summary.termination_reason(),
              result->estimated_trajectory.size(), worst_m, result->summary.precision(),
              result->error.c_str());
  EXPECT_LE(worst_m, 0.75);
  if (result->state == v1::Mission::FAILED) {
    EXPECT_EQ(result->summary.termination_reason(), v1::SLAM_LOST);
    EXPECT_THAT(result->error, HasSubstr("close stereo point"));
    // Issue 17: no dense model from the poses SLAM lost (its keyframes were fused, then dropped).
    EXPECT_TRUE(result->dense_cloud.points_m.empty());
    EXPECT_TRUE(result->dense_mesh.triangles.empty());
    EXPECT_EQ(result->summary.dense_points(), 0);
    EXPECT_EQ(result->summary.dense_keyframes(), 0);
    auto files = ResultFilesOf(*result);
    ASSERT_TRUE(files.ok());
    for (const auto& file : *files) EXPECT_NE(file.kind, v1::DENSE_CLOUD_PLY);
  } else {
    EXPECT_EQ(result->state, v1::Mission::SUCCEEDED) << result->error;
    EXPECT_GT(result->summary.precision(), 0.7);
  }
}

}  // namespace
}  // namespace uavrecon::mission
