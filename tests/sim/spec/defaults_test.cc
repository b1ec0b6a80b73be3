// The defaults are the thesis's experiments: one test per table row we encode.
#include "sim/spec/defaults.h"

#include <cmath>

#include "gtest/gtest.h"
#include "sim/spec/validate.h"

namespace uavrecon::spec {
namespace {

using uavrecon::v1::MissionSpec;

class DefaultsTest : public ::testing::Test {
 protected:
  MissionSpec spec_ = DefaultMissionSpec();
};

// Table 5.3 (proposed method) and Table 5.1 (helix baseline) share these rows.
TEST_F(DefaultsTest, Table53ShapeOfObjectIsCylinder) {
  EXPECT_EQ(spec_.scene().object().shape(), uavrecon::v1::CYLINDER);
}
TEST_F(DefaultsTest, Table53TextureIsOldScratchedMetal) {
  EXPECT_EQ(spec_.scene().texture().kind(), uavrecon::v1::SCRATCHED_METAL);
}
TEST_F(DefaultsTest, Table53HeightOfObjectIs4p5m) {
  EXPECT_DOUBLE_EQ(spec_.scene().object().cylinder().height_m(), 4.5);
}
TEST_F(DefaultsTest, Table53DiameterOfObjectIs2m) {
  EXPECT_DOUBLE_EQ(2.0 * spec_.scene().object().cylinder().radius_m(), 2.0);
}
TEST_F(DefaultsTest, Table53TrajectoryIsProposedAlgorithm) {
  EXPECT_EQ(spec_.planner().strategy(), uavrecon::v1::DENSITY_NBV);
}
TEST_F(DefaultsTest, Table53OneRotationPer4p5mHeight) {
  EXPECT_DOUBLE_EQ(spec_.planner().initial_helix_rotations(), 1.0);
  EXPECT_DOUBLE_EQ(spec_.planner().helix_height_m(), 4.5);
}
TEST_F(DefaultsTest, Table53PolarCoordinateSystemDiameterIs8m) {
  EXPECT_DOUBLE_EQ(2.0 * spec_.planner().polar_radius_m(), 8.0);
}
TEST_F(DefaultsTest, Table53AngularVelocityIs0p2RadPerSecond) {
  EXPECT_DOUBLE_EQ(spec_.planner().angular_velocity_rad_s(), 0.2);
}
TEST_F(DefaultsTest, Table53VerticalVelocityIs0p2MetresPerSecond) {
  EXPECT_DOUBLE_EQ(spec_.planner().vertical_velocity_m_s(), 0.2);
}
TEST_F(DefaultsTest, Table53VoxelResolutionIs0p4m) {
  EXPECT_DOUBLE_EQ(spec_.planner().voxel_resolution_m(), 0.4);
}
TEST_F(DefaultsTest, Table53NopThresholdIsFewerThan5PointsPerVoxel) {
  EXPECT_EQ(spec_.planner().nop_threshold(), 5);
}
TEST_F(DefaultsTest, Table53PitchOfUavIs10Degrees) {
  EXPECT_DOUBLE_EQ(spec_.planner().nbv_pitch_deg(), 10.0);
}
// Table 5.6 case 9: NBVs relocated +0.5 m along z.
TEST_F(DefaultsTest, Table56Case9NbvRaisedHalfMetre) {
  EXPECT_DOUBLE_EQ(spec_.planner().nbv_z_offset_m(), 0.5);
}
// Table 5.1: the baseline helix.
TEST_F(DefaultsTest, Table51TenRotationsPer4p5mHeight) {
  EXPECT_DOUBLE_EQ(spec_.planner().baseline_helix_rotations(), 10.0);
}
TEST_F(DefaultsTest, Table51PitchOfUavIs0Degrees) {
  EXPECT_DOUBLE_EQ(spec_.planner().helix_pitch_deg(), 0.0);
}
// Table 5.11: the double helix, 36 rotations in all over the up and down legs.
TEST_F(DefaultsTest, Table511ThirtySixRotationsUpAndDown) {
  EXPECT_DOUBLE_EQ(2.0 * spec_.planner().double_helix_rotations_per_leg(), 36.0);
}
// Thesis overall algorithm: F_THRESHOLD of 500 points.
TEST_F(DefaultsTest, OverallAlgorithmTerminationThresholdIs500Points) {
  EXPECT_EQ(spec_.planner().termination().points_growth_threshold(), 500);
}
// Issue 2 / ORB-SLAM2 settings.
TEST_F(DefaultsTest, CameraIs640x480At10Hz) {
  EXPECT_EQ(spec_.camera().width_px(), 640);
  EXPECT_EQ(spec_.camera().height_px(), 480);
  EXPECT_DOUBLE_EQ(spec_.camera().frame_rate_hz(), 10.0);
}
TEST_F(DefaultsTest, OrbSettingsAre1000Features8LevelsScale1p2) {
  EXPECT_EQ(spec_.slam().num_features(), 1000);
  EXPECT_EQ(spec_.slam().pyramid_levels(), 8);
  EXPECT_DOUBLE_EQ(spec_.slam().pyramid_scale_factor(), 1.2);
  EXPECT_EQ(spec_.slam().fast_threshold_initial(), 20);
  EXPECT_EQ(spec_.slam().fast_threshold_min(), 7);
}
TEST_F(DefaultsTest, VehicleIsTwoKilogramHexarotorWithTiltedRotors) {
  EXPECT_DOUBLE_EQ(spec_.vehicle().mass_kg(), 2.0);
  EXPECT_DOUBLE_EQ(spec_.vehicle().arm_length_m(), 0.25);
  EXPECT_DOUBLE_EQ(spec_.vehicle().rotor_tilt_deg(), 30.0);
  EXPECT_DOUBLE_EQ(spec_.vehicle().physics_rate_hz(), 500.0);
}
TEST_F(DefaultsTest, MetricThresholdsMatchArchitecture) {
  EXPECT_DOUBLE_EQ(spec_.eval().recall_threshold_m(), 0.10);
  EXPECT_DOUBLE_EQ(spec_.eval().precision_threshold_m(), 0.05);
  EXPECT_DOUBLE_EQ(spec_.eval().ground_truth_density_per_m2(), 400.0);
}

TEST_F(DefaultsTest, DefaultSpecIsValid) {
  const auto problems = FindSpecProblems(spec_);
  for (const auto& problem : problems) ADD_FAILURE() << problem.message;
}

TEST_F(DefaultsTest, EveryStrategyIsValidWithDefaults) {
  for (auto strategy : {uavrecon::v1::HELIX, uavrecon::v1::DOUBLE_HELIX,
                        uavrecon::v1::DENSITY_NBV, uavrecon::v1::DENSITY_NBV_PLUS}) {
    spec_.mutable_planner()->set_strategy(strategy);
    EXPECT_TRUE(ValidateMissionSpec(spec_).ok()) << strategy;
  }
}

TEST_F(DefaultsTest, EveryAnalyticShapeIsValidWithDefaults) {
  for (auto shape : {uavrecon::v1::CYLINDER, uavrecon::v1::CUBOID, uavrecon::v1::DOME}) {
    spec_.mutable_scene()->mutable_object()->set_shape(shape);
    EXPECT_TRUE(ValidateMissionSpec(spec_).ok()) << shape;
  }
}

}  // namespace
}  // namespace uavrecon::spec
