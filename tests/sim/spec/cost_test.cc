// Admission by cost (sim/spec/cost.h): the estimate of what a spec takes, and validation that
// refuses specs beyond the limits while every field is in range on its own.
#include "sim/spec/cost.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/spec/defaults.h"
#include "sim/spec/validate.h"

namespace uavrecon::spec {
namespace {
using ::testing::HasSubstr;
constexpr double kPi = 3.14159265358979323846;

// Issue 22: this spec passed validation and crashed the server with std::bad_alloc (1.6e10
// ground-truth samples), then again on every restart.
uavrecon::v1::MissionSpec HugeCylinderDenselySampled() {
  uavrecon::v1::MissionSpec spec = DefaultMissionSpec();
  spec.mutable_scene()->mutable_object()->mutable_cylinder()->set_radius_m(100);
  spec.mutable_scene()->mutable_object()->mutable_cylinder()->set_height_m(200);
  spec.mutable_planner()->set_polar_radius_m(110);
  spec.mutable_vehicle()->mutable_start_pose()->mutable_position_m()->set_x(110);
  spec.mutable_vehicle()->mutable_start_pose()->mutable_position_m()->set_y(0);
  spec.mutable_eval()->set_ground_truth_density_per_m2(1e5);
  return spec;
}

TEST(MissionCostTest, AreasOfTheBuiltInShapesLeaveOutTheFaceOnTheGround) {
  uavrecon::v1::ObjectSpec object;
  object.set_shape(uavrecon::v1::CYLINDER);
  object.mutable_cylinder()->set_radius_m(1);
  object.mutable_cylinder()->set_height_m(2);
  EXPECT_NEAR(AnalyticSurfaceArea_m2(object), 2 * kPi * 2 + kPi, 1e-12);
  object.set_shape(uavrecon::v1::CUBOID);
  object.mutable_cuboid()->set_size_x_m(1);
  object.mutable_cuboid()->set_size_y_m(2);
  object.mutable_cuboid()->set_height_m(3);
  EXPECT_DOUBLE_EQ(AnalyticSurfaceArea_m2(object), 2 * 3 * 3 + 2);
  object.set_shape(uavrecon::v1::DOME);
  object.mutable_dome()->set_radius_m(2);
  object.mutable_dome()->set_wall_height_m(1);
  EXPECT_NEAR(AnalyticSurfaceArea_m2(object), 2 * kPi * 2 * 1 + 2 * kPi * 4, 1e-12);
  object.set_shape(uavrecon::v1::MESH);
  EXPECT_EQ(AnalyticSurfaceArea_m2(object), -1);
}

TEST(MissionCostTest, EstimateOfTheReferenceSpecIsFarBelowTheDefaults) {
  const uavrecon::v1::MissionSpec spec = DefaultMissionSpec();
  const MissionCost cost = EstimateMissionCost(spec, AnalyticSurfaceArea_m2(spec.scene().object()));
  const CostLimits limits;
  EXPECT_GT(cost.ground_truth_samples, 0);
  EXPECT_LT(cost.ground_truth_samples, limits.max_ground_truth_samples / 100);
  EXPECT_DOUBLE_EQ(cost.camera_frames, spec.limits().max_sim_time_s() * spec.camera().frame_rate_hz());
  EXPECT_DOUBLE_EQ(cost.rays_per_frame, 2.0 * spec.camera().width_px() * spec.camera().height_px() *
                                            spec.camera().edge_samples_per_pixel());
  EXPECT_LT(cost.rays_per_frame, limits.max_rays_per_frame);
  EXPECT_LT(cost.physics_steps, limits.max_physics_steps);
  EXPECT_TRUE(ValidateMissionSpec(spec).ok());
}

TEST(MissionCostTest, TheCrashingSpecIsRefusedNamingTheFieldAndTheLimit) {
  const absl::Status status = ValidateMissionSpec(HugeCylinderDenselySampled());
  ASSERT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()),
              HasSubstr("eval.ground_truth_density_per_m2 of 100000 per m^2 over the object's 157079.6327 m^2"));
  EXPECT_THAT(std::string(status.message()), HasSubstr("1.570796327e+10 ground-truth samples, more than the limit of 5000000"));
  // A server that allows more admits it.
  ValidationOptions generous;
  generous.cost_limits.max_ground_truth_samples = 1e11;
  EXPECT_TRUE(ValidateMissionSpec(HugeCylinderDenselySampled(), generous).ok());
}

TEST(MissionCostTest, FramesRaysAndStepsHaveTheirLimitsToo) {
  uavrecon::v1::MissionSpec long_flight = DefaultMissionSpec();
  long_flight.mutable_limits()->set_max_sim_time_s(1e6);
  const std::string frames(ValidateMissionSpec(long_flight).message());
  EXPECT_THAT(frames, HasSubstr("limits.max_sim_time_s of 1000000 s at camera.frame_rate_hz"));
  EXPECT_THAT(frames, HasSubstr("camera frames, more than the limit"));

  uavrecon::v1::MissionSpec big_camera = DefaultMissionSpec();
  big_camera.mutable_camera()->set_width_px(4096);
  big_camera.mutable_camera()->set_height_px(4096);
  const std::string rays(ValidateMissionSpec(big_camera).message());
  EXPECT_THAT(rays, HasSubstr("camera.width_px x height_px of 4096 x 4096 px with"));
  EXPECT_THAT(rays, HasSubstr("rays per stereo frame, more than the limit"));
  ValidationOptions few_steps;
  few_steps.cost_limits.max_physics_steps = 1000;
  EXPECT_THAT(std::string(ValidateMissionSpec(DefaultMissionSpec(), few_steps).message()),
              HasSubstr("physics steps, more than the limit of 1000"));
}

TEST(MissionCostTest, AMeshUsesTheAreaItsInspectorMeasured) {
  uavrecon::v1::MissionSpec spec = DefaultMissionSpec();
  spec.mutable_scene()->mutable_object()->set_shape(uavrecon::v1::MESH);
  spec.mutable_scene()->mutable_object()->mutable_mesh()->set_path("part.obj");
  ValidationOptions options;
  options.check_files = true;
  options.base_dir = ::testing::TempDir();
  std::FILE* file = std::fopen((options.base_dir / "part.obj").c_str(), "w");
  ASSERT_NE(file, nullptr);
  std::fclose(file);
  options.inspect_mesh = [](const std::filesystem::path&, const uavrecon::v1::MeshSpec&) -> absl::StatusOr<MeshFacts> {
    MeshFacts facts;
    facts.footprint_radius_m = 1;
    facts.top_z_m = 2;
    facts.surface_area_m2 = 1e5;  // at 400 per m^2: 4e7 samples
    return facts;
  };
  EXPECT_THAT(std::string(ValidateMissionSpec(spec, options).message()),
              HasSubstr("over the object's 100000 m^2 is 40000000 ground-truth samples"));
}

}  // namespace
}  // namespace uavrecon::spec
