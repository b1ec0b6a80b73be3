// Issue 18: the default mission on objects the defaults were not designed around (only the
// object changed, at the default 640x480: at 320x240 a pixel is twice the angle and the view
// above the overhang's tip is no longer well enough constrained to track, docs/slam.md). Each
// flies the size-free first flight and one NBV round without SLAM loss or collision, and never
// climbs far above the object's top.
// The full missions are in docs/experiments.md ("Issue 18").
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "sim/mission/mission_runner.h"
#include "sim/spec/defaults.h"
#include "sim/world/revolved_mesh.h"

namespace uavrecon::mission {
namespace {
namespace v1 = ::uavrecon::v1;

// Long enough for the first flight and the first NBV round: objects whose top is found late
// (a tall climb, a wide object seen 1.6 m away) need `mission_time_s` 90.
v1::MissionSpec ShortDefaultSpec(double mission_time_s = 60.0) {
  v1::MissionSpec spec = spec::DefaultMissionSpec();
  spec.mutable_planner()->mutable_termination()->set_max_mission_time_s(mission_time_s);
  spec.mutable_limits()->set_max_sim_time_s(mission_time_s + 15.0);
  return spec;
}

struct Flight {
  double highest_camera_z_m = 0.0;
};

// Runs `spec` and checks the clean ending; returns what the true trajectory shows.
Flight ExpectCleanMission(const v1::MissionSpec& spec, const RunOptions& options, const char* name) {
  auto result = RunMission(spec, options, nullptr, nullptr);
  EXPECT_TRUE(result.ok()) << result.status();
  if (!result.ok()) return {};
  EXPECT_EQ(result->state, v1::Mission::SUCCEEDED) << name << ": " << result->error;
  EXPECT_EQ(result->summary.collisions_size(), 0) << name;
  EXPECT_GE(result->nbv_plans.size(), 1u) << name;
  Flight flight;
  for (const auto& pose : result->true_trajectory) {
    flight.highest_camera_z_m = std::max(flight.highest_camera_z_m, pose.T_world_camera.translation().z());
  }
  std::printf("%s: %s, %lld points, recall %.3f, precision %.3f, dense recall %.3f, highest camera %.2f m\n", name,
              v1::Mission::State_Name(result->state).c_str(), static_cast<long long>(result->summary.map_points()),
              result->summary.recall(),
              result->summary.precision(), result->summary.dense_recall(), flight.highest_camera_z_m);
  return flight;
}

v1::MissionSpec WithCylinder(double radius_m, double height_m) {
  v1::MissionSpec spec = ShortDefaultSpec();
  spec.mutable_scene()->mutable_object()->mutable_cylinder()->set_radius_m(radius_m);
  spec.mutable_scene()->mutable_object()->mutable_cylinder()->set_height_m(height_m);
  return spec;
}

// The thesis's helix would end at 5 m, 3.5 m above this object's top.
TEST(AnyObjectTest, ShortCylinderIsCircledJustAboveItsTop) {
  const Flight flight = ExpectCleanMission(WithCylinder(1.0, 1.5), {}, "cylinder 1.5 m");
  EXPECT_LT(flight.highest_camera_z_m, 1.5 + 0.5 + 0.5);
}

TEST(AnyObjectTest, TallCylinderClimbsToTheHelixHeightBound) {
  const Flight flight = ExpectCleanMission(WithCylinder(1.0, 7.0), {}, "cylinder 7 m");
  EXPECT_GT(flight.highest_camera_z_m, 4.5);
}

TEST(AnyObjectTest, LowWideBox) {
  v1::MissionSpec spec = ShortDefaultSpec();
  spec.mutable_scene()->mutable_object()->set_shape(v1::CUBOID);
  auto* box = spec.mutable_scene()->mutable_object()->mutable_cuboid();
  box->set_size_x_m(3.0);
  box->set_size_y_m(1.0);
  box->set_height_m(1.5);
  const Flight flight = ExpectCleanMission(spec, {}, "box 3 x 1 x 1.5 m");
  EXPECT_LT(flight.highest_camera_z_m, 1.5 + 0.5 + 0.5);
}

TEST(AnyObjectTest, GeneratedMeshWithAnOverhangAndANarrowTop) {
  const std::filesystem::path dir = ::testing::TempDir();
  auto mesh = world::RevolveProfile(world::OverhangNarrowTopProfile(), 96);
  ASSERT_TRUE(mesh.ok());
  ASSERT_TRUE(world::WriteObjFile(*mesh, dir / "overhang.obj").ok());
  v1::MissionSpec spec = ShortDefaultSpec(90.0);
  spec.mutable_scene()->mutable_object()->set_shape(v1::MESH);
  auto* file = spec.mutable_scene()->mutable_object()->mutable_mesh();
  file->set_path("overhang.obj");
  file->set_scale(1.0);
  file->set_rest_on_ground(true);
  RunOptions options;
  options.base_dir = dir;
  const Flight flight = ExpectCleanMission(spec, options, "overhang mesh 3.4 m");
  EXPECT_LT(flight.highest_camera_z_m, 3.4 + 0.5 + 0.5);
}

// Its widest part 1.6 m from the polar cylinder (the thesis's object: 3 m). Its first flight
// climbs further before the top is in view (the view at 1.6 m is 2 m tall), so it gets longer.
TEST(AnyObjectTest, WideCylinderNearThePolarCylinder) {
  v1::MissionSpec spec = WithCylinder(2.4, 3.0);
  spec.mutable_planner()->mutable_termination()->set_max_mission_time_s(90.0);
  spec.mutable_limits()->set_max_sim_time_s(105.0);
  ExpectCleanMission(spec, {}, "cylinder r 2.4 m");
}

}  // namespace
}  // namespace uavrecon::mission
