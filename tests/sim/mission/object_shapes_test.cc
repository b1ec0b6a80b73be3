// Missions on the objects the thesis could not do (issue 7): the sharp-edged cuboid and the
// dome fly the initial helix and an NBV round without touching the object; the feature-poor
// glass fails with a clear SLAM-lost reason, with nothing else in view and with the textured
// gravel ground in view (where it once kept reporting OK while drifting 1 m).
#include <algorithm>
#include <cstdio>
#include <map>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/mission/mission_runner.h"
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
  // The map is of the object, not a smear: most points lie within 5 cm of its surface. (At
  // 320x240 a pixel of disparity is twice the depth of 640x480, so precision@5 cm is about
  // 0.8 here against 0.95 at the reference resolution.)
  EXPECT_GT(result.summary.precision(), 0.7);
}

TEST(ObjectShapesTest, CuboidWithSharpEdgesFliesWithoutCollision) {
  auto result = RunMission(ShortMissionOn(v1::CUBOID), {}, nullptr, nullptr);
  ASSERT_TRUE(result.ok()) << result.status();
  ExpectCleanFlight(*result);
}

TEST(ObjectShapesTest, DomeFliesWithoutCollision) {
  auto result = RunMission(ShortMissionOn(v1::DOME), {}, nullptr, nullptr);
  ASSERT_TRUE(result.ok()) << result.status();
  ExpectCleanFlight(*result);
}

TEST(ObjectShapesTest, GlassWithNothingElseInViewFailsWithSlamLost) {
  v1::MissionSpec spec = ShortMissionOn(v1::CYLINDER);
  spec.mutable_scene()->mutable_texture()->set_kind(v1::GLASS);
  spec.mutable_scene()->mutable_ground()->set_enabled(false);
  auto result = RunMission(spec, {}, nullptr, nullptr);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->state, v1::Mission::FAILED);
  EXPECT_EQ(result->summary.termination_reason(), v1::SLAM_LOST);
  EXPECT_THAT(result->error, HasSubstr("GLASS"));
  EXPECT_LT(result->summary.sim_time_s(), 20.0);
}

// Issue 5 and 7: on glass the gravel ground carries tracking, but the glass gives the pose
// little to hold on to. Either SLAM says it is lost (the mission fails naming GLASS), or every
// pose it reports is within 0.5 m of the truth and the object cloud is right.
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
  EXPECT_LE(worst_m, 0.5);
  if (result->state == v1::Mission::FAILED) {
    EXPECT_EQ(result->summary.termination_reason(), v1::SLAM_LOST);
    EXPECT_THAT(result->error, HasSubstr("GLASS"));
  } else {
    EXPECT_EQ(result->state, v1::Mission::SUCCEEDED) << result->error;
    EXPECT_GT(result->summary.precision(), 0.7);
  }
}

}  // namespace
}  // namespace uavrecon::mission
