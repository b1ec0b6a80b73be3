// One source of rules (issue 23): a section value that breaks the spec's rules is refused with
// the same sentence by the whole-spec validator and by the module that consumes the section,
// so `uavrecon spec validate`, the server and a direct user of a module can never disagree
// (physics_rate_hz was bounded at 20000 in one and 100000 in the other).
#include <functional>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/camera/renderer.h"
#include "sim/dense/dense_mapper.h"
#include "sim/planner/planner.h"
#include "sim/slam/stereo_slam.h"
#include "sim/spec/defaults.h"
#include "sim/spec/validate.h"
#include "sim/vehicle/hexarotor.h"
#include "sim/world/scene.h"

namespace uavrecon::mission {
namespace {

namespace v1 = uavrecon::v1;
using ::testing::HasSubstr;

struct Case {
  std::string sentence;  // what both must say
  std::function<void(v1::MissionSpec*)> mutate;
};

// The status of the module that consumes the mutated section.
using ModuleCheck = std::function<absl::Status(const v1::MissionSpec& spec)>;

void ExpectBothRefuse(const std::vector<Case>& cases, const ModuleCheck& module) {
  for (const Case& c : cases) {
    v1::MissionSpec spec = spec::DefaultMissionSpec();
    c.mutate(&spec);
    spec::ValidationOptions options;
    options.check_files = false;
    const absl::Status whole = spec::ValidateMissionSpec(spec, options);
    EXPECT_THAT(std::string(whole.message()), HasSubstr(c.sentence)) << c.sentence;
    const absl::Status part = module(spec);
    EXPECT_EQ(part.code(), absl::StatusCode::kInvalidArgument) << c.sentence;
    EXPECT_THAT(std::string(part.message()), HasSubstr(c.sentence));
  }
}

TEST(SectionRulesAgreeTest, VehicleValidationAndHexarotorCreate) {
  ExpectBothRefuse(
      {{"vehicle.physics_rate_hz must be in (0, 20000], got 50000",
        [](v1::MissionSpec* s) {
          s->mutable_vehicle()->set_physics_rate_hz(50000);
          s->mutable_camera()->set_frame_rate_hz(10);
        }},
       {"vehicle.mass_kg must be in (0, 1000], got -1", [](v1::MissionSpec* s) { s->mutable_vehicle()->set_mass_kg(-1); }},
       {"vehicle.wind.constant_velocity_m_s.x must be in [-100, 100], got 200",
        [](v1::MissionSpec* s) { s->mutable_vehicle()->mutable_wind()->mutable_constant_velocity_m_s()->set_x(200); }},
       {"vehicle.max_rotor_thrust_n is too low to hover with margin",
        [](v1::MissionSpec* s) { s->mutable_vehicle()->set_max_rotor_thrust_n(2.0); }}},
      [](const v1::MissionSpec& spec) { return vehicle::Hexarotor::ValidateSpec(spec.vehicle()); });
}

TEST(SectionRulesAgreeTest, CameraValidationAndRendererCreate) {
  auto scene = world::Scene::Create(spec::DefaultMissionSpec().scene(), 1);
  ASSERT_TRUE(scene.ok()) << scene.status();
  ExpectBothRefuse(
      {{"camera.width_px must be in [16, 4096], got 8", [](v1::MissionSpec* s) { s->mutable_camera()->set_width_px(8); }},
       {"camera.horizontal_fov_deg must be in [10, 160], got 170",
        [](v1::MissionSpec* s) { s->mutable_camera()->set_horizontal_fov_deg(170); }}},
      [&](const v1::MissionSpec& spec) {
        return camera::StereoRenderer::Create(spec.camera(), scene->get(), 1).status();
      });
}

TEST(SectionRulesAgreeTest, SlamValidationAndStereoSlamCreate) {
  const geometry::StereoCameraModel camera = camera::IntrinsicsFromSpec(spec::DefaultMissionSpec().camera());
  ExpectBothRefuse(
      {{"slam.num_features must be in [100, 20000], got 60", [](v1::MissionSpec* s) { s->mutable_slam()->set_num_features(60); }},
       {"slam.mapping_thread must be false", [](v1::MissionSpec* s) { s->mutable_slam()->set_mapping_thread(true); }}},
      [&](const v1::MissionSpec& spec) {
        return slam::StereoSlam::Create(spec.slam(), camera, Eigen::Isometry3d::Identity()).status();
      });
}

TEST(SectionRulesAgreeTest, PlannerValidationAndCreatePlanner) {
  ExpectBothRefuse(
      {{"planner.voxel_resolution_m must be in (0, 50], got 80",
        [](v1::MissionSpec* s) { s->mutable_planner()->set_voxel_resolution_m(80); }},
       {"planner.nbv_plus.top_pitch_deg must be in (0, 60], got 0",
        [](v1::MissionSpec* s) { s->mutable_planner()->mutable_nbv_plus()->set_top_pitch_deg(0); }}},
      [](const v1::MissionSpec& spec) {
        return planner::CreatePlanner(spec.planner(), Eigen::Vector3d(4, 0, 0), 3.14159).status();
      });
}

TEST(SectionRulesAgreeTest, DenseValidationAndDenseMapperCreate) {
  const geometry::StereoCameraModel camera{640, 480, 381.4, 381.4, 319.5, 239.5, 0.11};
  ExpectBothRefuse(
      {{"dense.block_size_px must be odd, got 12", [](v1::MissionSpec* s) { s->mutable_dense()->set_block_size_px(12); }},
       {"dense.truncation_m must be at least 2 x dense.voxel_size_m (0.04), got 0.03",
        [](v1::MissionSpec* s) { s->mutable_dense()->set_truncation_m(0.03); }},
       {"dense.num_disparities must be in [16, 256], got 512",
        [](v1::MissionSpec* s) { s->mutable_dense()->set_num_disparities(512); }}},
      [&camera](const v1::MissionSpec& spec) { return dense::DenseMapper::Create(spec.dense(), camera).status(); });
}

}  // namespace
}  // namespace uavrecon::mission
