#include "sim/spec/validate.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/spec/defaults.h"
#include "sim/spec/json.h"

namespace uavrecon::spec {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::SizeIs;
using uavrecon::v1::MissionSpec;
namespace v1 = ::uavrecon::v1;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Paths of every problem found, in order.
std::vector<std::string> ProblemPaths(const MissionSpec& spec,
                                      const ValidationOptions& options = {}) {
  std::vector<std::string> paths;
  for (const auto& problem : FindSpecProblems(spec, options)) paths.push_back(problem.field_path);
  return paths;
}

std::string OnlyProblem(const MissionSpec& spec, const ValidationOptions& options = {}) {
  const auto problems = FindSpecProblems(spec, options);
  EXPECT_THAT(problems, SizeIs(1));
  return problems.empty() ? "" : problems.front().message;
}

TEST(ValidateTest, NegativeVoxelResolutionMessageNamesFieldAndValue) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_planner()->set_voxel_resolution_m(-0.4);
  EXPECT_EQ(OnlyProblem(spec), "planner.voxel_resolution_m must be in (0, 50], got -0.4");
}

TEST(ValidateTest, ZeroMassIsRejected) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_vehicle()->set_mass_kg(0.0);
  EXPECT_EQ(OnlyProblem(spec), "vehicle.mass_kg must be in (0, 1000], got 0");
}

TEST(ValidateTest, NaNAndInfinityAreNamed) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_planner()->set_angular_velocity_rad_s(kNaN);
  spec.mutable_camera()->set_baseline_m(kInf);
  spec.mutable_vehicle()->mutable_wind()->mutable_constant_velocity_m_s()->set_y(-kInf);
  const auto problems = FindSpecProblems(spec);
  ASSERT_THAT(problems, SizeIs(3));
  EXPECT_EQ(problems[0].message,
            "vehicle.wind.constant_velocity_m_s.y must be a finite number, got -Infinity");
  EXPECT_EQ(problems[1].message, "camera.baseline_m must be a finite number, got Infinity");
  EXPECT_EQ(problems[2].message,
            "planner.angular_velocity_rad_s must be a finite number, got NaN");
}

TEST(ValidateTest, NaNFromJsonIsCaught) {
  auto spec = MissionSpecFromJson(R"({"eval": {"recall_threshold_m": "NaN"}})");
  ASSERT_TRUE(spec.ok()) << spec.status();
  EXPECT_THAT(ProblemPaths(*spec), ElementsAre("eval.recall_threshold_m"));
}

TEST(ValidateTest, OutOfRangeValuesAreNamed) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_camera()->set_width_px(100000);
  spec.mutable_scene()->mutable_light()->set_ambient(1.5);
  spec.mutable_slam()->set_pyramid_scale_factor(1.0);
  EXPECT_THAT(ProblemPaths(spec),
              ElementsAre("scene.light.ambient", "camera.width_px", "slam.pyramid_scale_factor"));
}

TEST(ValidateTest, UnspecifiedEnumsAreRejected) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_planner()->set_strategy(uavrecon::v1::PLANNER_STRATEGY_UNSPECIFIED);
  spec.mutable_scene()->mutable_texture()->set_kind(uavrecon::v1::TEXTURE_KIND_UNSPECIFIED);
  const auto problems = FindSpecProblems(spec);
  ASSERT_THAT(problems, SizeIs(2));
  EXPECT_EQ(problems[0].message, "scene.texture.kind must be set, got TEXTURE_KIND_UNSPECIFIED");
  EXPECT_EQ(problems[1].message,
            "planner.strategy must be set, got PLANNER_STRATEGY_UNSPECIFIED");
}

TEST(ValidateTest, UnknownEnumNumberIsRejected) {
  auto spec = MissionSpecFromJson(R"({"scene": {"object": {"shape": 42}}})");
  if (!spec.ok()) {
    // Either the parser or the validator must refuse it, with the field's name.
    EXPECT_THAT(std::string(spec.status().message()), HasSubstr("shape"));
    return;
  }
  EXPECT_THAT(ProblemPaths(*spec), ElementsAre("scene.object.shape"));
}

TEST(ValidateTest, PolarCylinderMustEncloseObjectWithRoomForVehicle) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_planner()->set_polar_radius_m(1.5);
  EXPECT_EQ(OnlyProblem(spec),
            "planner.polar_radius_m must leave 0.5 m between the vehicle (radius 0.4 m) and the "
            "object (footprint radius 1 m): need >= 1.9, got 1.5");
}

TEST(ValidateTest, CuboidFootprintIsItsHalfDiagonal) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_scene()->mutable_object()->set_shape(uavrecon::v1::CUBOID);
  spec.mutable_scene()->mutable_object()->mutable_cuboid()->set_size_x_m(6.0);
  spec.mutable_scene()->mutable_object()->mutable_cuboid()->set_size_y_m(6.0);
  // Half-diagonal 4.243 m + 0.4 m + 0.5 m > 4 m; and the start pose is inside the box.
  EXPECT_THAT(ProblemPaths(spec),
              ElementsAre("planner.polar_radius_m", "vehicle.start_pose.position_m"));
}

TEST(ValidateTest, CameraRateMustDividePhysicsRate) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_camera()->set_frame_rate_hz(30.0);  // 500 / 30 is not whole.
  EXPECT_EQ(OnlyProblem(spec),
            "camera.frame_rate_hz must divide vehicle.physics_rate_hz (500) into a whole number "
            "of steps, got 30");
  spec.mutable_camera()->set_frame_rate_hz(20.0);
  EXPECT_TRUE(FindSpecProblems(spec).empty());
}

TEST(ValidateTest, VehicleThatCannotHoverIsRejected) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_vehicle()->set_max_rotor_thrust_n(4.0);  // 6 * 4 * cos 30 = 20.8 N < 1.25 * 19.6.
  EXPECT_THAT(OnlyProblem(spec), HasSubstr("vehicle.max_rotor_thrust_n is too low to hover"));
}

TEST(ValidateTest, CrossFieldOrderingsAreChecked) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_slam()->set_fast_threshold_min(30);
  spec.mutable_planner()->mutable_crop_box()->set_max_z_m(-1.0);
  EXPECT_THAT(ProblemPaths(spec),
              ElementsAre("slam.fast_threshold_min", "planner.crop_box.max_z_m"));
}

TEST(ValidateTest, MeshNeedsAnExistingFileWithAKnownExtension) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_scene()->mutable_object()->set_shape(uavrecon::v1::MESH);
  EXPECT_EQ(OnlyProblem(spec),
            "scene.object.mesh.path must name a OBJ, PLY or STL mesh file, got an empty path");
  spec.mutable_scene()->mutable_object()->mutable_mesh()->set_path("statue.fbx");
  EXPECT_EQ(OnlyProblem(spec),
            "scene.object.mesh.path must end in .obj, .ply, .stl, got \"statue.fbx\"");
  spec.mutable_scene()->mutable_object()->mutable_mesh()->set_path("missing/statue.obj");
  EXPECT_EQ(OnlyProblem(spec),
            "scene.object.mesh.path names a file that does not exist: \"missing/statue.obj\"");
}

TEST(ValidateTest, RelativePathsResolveAgainstBaseDir) {
  const std::filesystem::path dir = ::testing::TempDir();
  std::ofstream(dir / "statue.OBJ") << "v 0 0 0\n";
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_scene()->mutable_object()->set_shape(uavrecon::v1::MESH);
  spec.mutable_scene()->mutable_object()->mutable_mesh()->set_path("statue.OBJ");
  ValidationOptions options;
  options.base_dir = dir;
  EXPECT_TRUE(FindSpecProblems(spec, options).empty());
  options.base_dir = dir / "elsewhere";
  EXPECT_THAT(ProblemPaths(spec, options), ElementsAre("scene.object.mesh.path"));
}

TEST(ValidateTest, MeshInspectorFailureAndFootprintAreUsed) {
  const std::filesystem::path dir = ::testing::TempDir();
  std::ofstream(dir / "broken.stl") << "not a mesh";
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_scene()->mutable_object()->set_shape(uavrecon::v1::MESH);
  spec.mutable_scene()->mutable_object()->mutable_mesh()->set_path("broken.stl");
  ValidationOptions options;
  options.base_dir = dir;
  options.inspect_mesh = [](const std::filesystem::path&,
                            const uavrecon::v1::MeshSpec&) -> absl::StatusOr<MeshFacts> {
    return absl::InvalidArgumentError("no triangles");
  };
  EXPECT_EQ(OnlyProblem(spec, options), "scene.object.mesh.path cannot be loaded: no triangles");

  options.inspect_mesh = [](const std::filesystem::path&,
                            const uavrecon::v1::MeshSpec&) -> absl::StatusOr<MeshFacts> {
    return MeshFacts{.footprint_radius_m = 3.7, .top_z_m = 2.0};
  };
  EXPECT_THAT(ProblemPaths(spec, options),
              ElementsAre("planner.polar_radius_m", "vehicle.start_pose.position_m"));
}

TEST(ValidateTest, ImageTextureNeedsAnImageFile) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_scene()->mutable_texture()->set_kind(uavrecon::v1::IMAGE);
  spec.mutable_scene()->mutable_texture()->set_image_path("wall.gif");
  EXPECT_EQ(OnlyProblem(spec),
            "scene.texture.image_path must end in .png, .jpg, .jpeg, got \"wall.gif\"");
}

TEST(ValidateTest, GroundTextureIsOnlyCheckedWhenGroundIsEnabled) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_scene()->mutable_ground()->mutable_texture()->set_tile_size_m(-1.0);
  EXPECT_THAT(ProblemPaths(spec), ElementsAre("scene.ground.texture.tile_size_m"));
  spec.mutable_scene()->mutable_ground()->set_enabled(false);
  EXPECT_TRUE(FindSpecProblems(spec).empty());
}

TEST(ValidateTest, FiveMistakesGiveFiveNamedErrors) {
  auto spec = MissionSpecFromJson(R"({
    "camera": {"width_px": 0},
    "planner": {"voxel_resolution_m": -0.4, "nop_threshold": 0, "polar_radius_m": 1.2},
    "limits": {"max_sim_time_s": "-Infinity"}
  })");
  ASSERT_TRUE(spec.ok()) << spec.status();
  EXPECT_THAT(ProblemPaths(*spec),
              ElementsAre("camera.width_px", "planner.voxel_resolution_m", "planner.nop_threshold",
                          "planner.polar_radius_m", "limits.max_sim_time_s"));
  const absl::Status status = ValidateMissionSpec(*spec);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(std::count(status.message().begin(), status.message().end(), '\n'), 4);
}

TEST(ValidateTest, LongDisplayNameIsRejected) {
  MissionSpec spec = DefaultMissionSpec();
  spec.set_display_name(std::string(300, 'x'));
  EXPECT_EQ(OnlyProblem(spec), "display_name must be at most 256 bytes, got 300");
}

}  // namespace
}  // namespace uavrecon::spec

namespace uavrecon::spec {
namespace {

TEST(ValidateDenseTest, DefaultsAreOnAndValid) {
  const MissionSpec spec = DefaultMissionSpec();
  EXPECT_TRUE(spec.dense().enabled());
  EXPECT_TRUE(FindSpecProblems(spec).empty());
}

TEST(ValidateDenseTest, BadNumbersAreNamedWithTheRule) {
  MissionSpec spec = DefaultMissionSpec();
  auto* dense = spec.mutable_dense();
  dense->set_truncation_m(0.03);  // under 2 voxels of 2 cm
  dense->set_max_depth_m(0.4);    // under min_depth_m
  dense->set_block_size_px(12);
  dense->set_num_disparities(40);
  dense->set_edge_margin_px(-1);
  const auto problems = FindSpecProblems(spec);
  std::vector<std::string> messages;
  for (const auto& p : problems) messages.push_back(p.message);
  EXPECT_THAT(messages, ElementsAre("dense.truncation_m must be at least 2 x dense.voxel_size_m (0.04), got 0.03",
                                    "dense.max_depth_m must be above dense.min_depth_m (0.5), got 0.4",
                                    "dense.block_size_px must be odd, got 12",
                                    "dense.num_disparities must be a multiple of 16, got 40",
                                    HasSubstr("dense.edge_margin_px")));
  dense->set_voxel_size_m(kNaN);
  EXPECT_THAT(ProblemPaths(spec), ::testing::Contains("dense.voxel_size_m"));
}

TEST(ValidateDenseTest, ABlockAsLargeAsTheImageIsNamed) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_camera()->set_width_px(64);
  spec.mutable_camera()->set_height_px(21);
  spec.mutable_dense()->set_block_size_px(21);
  EXPECT_THAT(ProblemPaths(spec), ::testing::Contains("dense.block_size_px"));
  spec.mutable_dense()->set_block_size_px(19);
  EXPECT_THAT(ProblemPaths(spec), ::testing::Not(::testing::Contains("dense.block_size_px")));
}

TEST(ValidateDenseTest, AnOffSectionIsNotChecked) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_dense()->Clear();  // enabled false, every number 0
  EXPECT_TRUE(FindSpecProblems(spec).empty());
  auto parsed = MissionSpecFromJson(R"({"dense": {"enabled": false}})");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_FALSE(parsed->dense().enabled());
  EXPECT_EQ(parsed->dense().voxel_size_m(), 0.02);  // the rest keeps the defaults
}

// planner.map_source (issue 17): the thesis's SPARSE by default; DENSE needs the dense model
// and a refresh period; a spec from before the field (UNSPECIFIED) reads as SPARSE.
TEST(ValidatePlannerMapSourceTest, DenseNeedsTheDenseModelAndAPeriod) {
  MissionSpec spec = DefaultMissionSpec();
  EXPECT_EQ(spec.planner().map_source(), v1::SPARSE);
  spec.mutable_planner()->set_map_source(v1::MAP_SOURCE_UNSPECIFIED);
  EXPECT_TRUE(FindSpecProblems(spec).empty());
  spec.mutable_planner()->set_map_source(v1::DENSE);
  EXPECT_TRUE(FindSpecProblems(spec).empty());
  spec.mutable_planner()->set_dense_map_period_s(0);
  EXPECT_THAT(ProblemPaths(spec), ElementsAre("planner.dense_map_period_s"));
  spec.mutable_planner()->set_dense_map_period_s(5);
  spec.mutable_dense()->set_enabled(false);
  const auto problems = FindSpecProblems(spec);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].message, "planner.map_source DENSE needs the dense model: dense.enabled is false");
  spec.mutable_planner()->set_map_source(static_cast<v1::MapSource>(7));
  EXPECT_THAT(ProblemPaths(spec), ElementsAre("planner.map_source"));
  auto parsed = MissionSpecFromJson(R"({"planner": {"map_source": "DENSE"}})");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->planner().map_source(), v1::DENSE);
}

// COVERAGE_NBV (issue 19): plans on the dense depth maps, so it needs the dense model; its
// section is checked only when it is the strategy, each field by name.
TEST(ValidatePlannerCoverageTest, CoverageNeedsTheDenseModelAndValidOptions) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_planner()->set_strategy(v1::COVERAGE_NBV);
  EXPECT_TRUE(FindSpecProblems(spec).empty());
  spec.mutable_dense()->set_enabled(false);
  const auto problems = FindSpecProblems(spec);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].message,
            "planner.strategy COVERAGE_NBV plans on the dense model's depth maps: dense.enabled is false");
  spec.mutable_dense()->set_enabled(true);
  auto* coverage = spec.mutable_planner()->mutable_coverage();
  coverage->set_occupancy_resolution_m(0);
  coverage->set_pitches_deg(1, 60.0);
  coverage->set_min_gain_voxels(0);
  EXPECT_THAT(ProblemPaths(spec), ElementsAre("planner.coverage.occupancy_resolution_m",
                                              "planner.coverage.pitches_deg[1]", "planner.coverage.min_gain_voxels"));
  coverage->clear_pitches_deg();
  EXPECT_THAT(ProblemPaths(spec), ::testing::Contains("planner.coverage.pitches_deg"));
  // A round's candidates are bounded: 1 deg x 5 cm x 16 pitches would be 2.4 million views.
  for (int i = 0; i < 16; ++i) coverage->add_pitches_deg(0.0);
  coverage->set_occupancy_resolution_m(0.1);
  coverage->set_min_gain_voxels(10);
  coverage->set_bearing_step_deg(1.0);
  coverage->set_height_step_m(0.05);
  const auto candidates = FindSpecProblems(spec);
  ASSERT_EQ(candidates.size(), 1u);
  EXPECT_THAT(candidates[0].message, HasSubstr("planner.coverage.height_step_m with bearing_step_deg 1, 16 pitches"));
  EXPECT_THAT(candidates[0].message, HasSubstr("more than 50000"));
  coverage->set_bearing_step_deg(20.0);
  coverage->set_height_step_m(0.5);
  coverage->clear_pitches_deg();
  coverage->add_pitches_deg(0.0);
  EXPECT_TRUE(FindSpecProblems(spec).empty());
  // So is the snapshot's memory: 2 cm voxels over the default 20 m tall crop box are 1.3e8.
  coverage->set_occupancy_resolution_m(0.02);
  EXPECT_THAT(ProblemPaths(spec), ElementsAre("planner.coverage.occupancy_resolution_m"));
  // Another strategy ignores the section.
  spec.mutable_planner()->set_strategy(v1::DENSITY_NBV);
  EXPECT_TRUE(FindSpecProblems(spec).empty());
}

// KNOWN_MODEL_COVERAGE (issue 24): scored on the dense model; its own section and the coverage
// section's geometry are checked, each field by name.
TEST(ValidatePlannerKnownModelTest, TheBaselineNeedsTheDenseModelAndValidOptions) {
  MissionSpec spec = DefaultMissionSpec();
  spec.mutable_planner()->set_strategy(v1::KNOWN_MODEL_COVERAGE);
  EXPECT_TRUE(FindSpecProblems(spec).empty());
  spec.mutable_dense()->set_enabled(false);
  const auto problems = FindSpecProblems(spec);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].message,
            "planner.strategy KNOWN_MODEL_COVERAGE is scored on the dense model: dense.enabled is false");
  spec.mutable_dense()->set_enabled(true);
  auto* known = spec.mutable_planner()->mutable_known_model();
  known->set_target_coverage(0.0);
  known->set_min_gain_samples(0);
  known->set_max_views(5000);
  known->set_first_tour_coverage(1.5);
  known->set_max_slant_across_rows_deg(95.0);
  spec.mutable_planner()->mutable_coverage()->set_bearing_step_deg(0.0);
  EXPECT_THAT(ProblemPaths(spec),
              ElementsAre("planner.coverage.bearing_step_deg", "planner.known_model.target_coverage",
                          "planner.known_model.min_gain_samples", "planner.known_model.max_views",
                          "planner.known_model.first_tour_coverage",
                          "planner.known_model.max_slant_across_rows_deg"));
  spec.mutable_planner()->set_strategy(v1::HELIX);  // another strategy ignores both sections
  EXPECT_TRUE(FindSpecProblems(spec).empty());
}

}  // namespace
}  // namespace uavrecon::spec
