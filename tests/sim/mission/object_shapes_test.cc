// Missions on the objects the thesis could not do (issue 7): the sharp-edged cuboid and the
// dome fly the initial helix and an NBV round without touching the object; the feature-poor
// glass, with nothing else in view, fails with a clear SLAM-lost reason.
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

}  // namespace
}  // namespace uavrecon::mission
