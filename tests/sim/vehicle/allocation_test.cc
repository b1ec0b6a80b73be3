#include "sim/vehicle/allocation.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <iostream>

#include "gtest/gtest.h"
#include "sim/geometry/angles.h"
#include "sim/spec/defaults.h"

namespace uavrecon::vehicle {
namespace {

using geometry::DegToRad;

TEST(AllocationTest, FullRankAtDefaultTilt) {
  const Matrix6d a = AllocationMatrix(0.25, DegToRad(30.0), 0.016);
  EXPECT_EQ(AllocationRank(a), 6);
  const Eigen::JacobiSVD<Matrix6d> svd(a);
  std::cout << "[ figures  ] allocation singular values at 30 deg: "
            << svd.singularValues().transpose() << "\n";
  EXPECT_GT(svd.singularValues()(5), 0.05);
}

TEST(AllocationTest, PlanarHexarotorHasRankFour) {
  EXPECT_EQ(AllocationRank(AllocationMatrix(0.25, 0.0, 0.016)), 4);
}

TEST(AllocationTest, FullRankForSmallAndSteepTilts) {
  EXPECT_EQ(AllocationRank(AllocationMatrix(0.25, DegToRad(5.0), 0.016)), 6);
  EXPECT_EQ(AllocationRank(AllocationMatrix(0.25, DegToRad(60.0), 0.016)), 6);
}

TEST(AllocationTest, LayoutHasSixtyDegreeSpacingAndAlternatingTiltAndSpin) {
  const RotorLayout layout = HexarotorLayout(0.25, DegToRad(30.0));
  for (int i = 0; i < kNumRotors; ++i) {
    const Eigen::Vector3d& p = layout.hub_position_m[i];
    const Eigen::Vector3d& n = layout.thrust_axis[i];
    EXPECT_NEAR(p.norm(), 0.25, 1e-12);
    EXPECT_NEAR(p.z(), 0.0, 1e-12);
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    EXPECT_NEAR(n.z(), std::cos(DegToRad(30.0)), 1e-12);  // tilted by 30 deg
    EXPECT_NEAR(n.dot(p), 0.0, 1e-12);                    // about the arm
    const Eigen::Vector3d& next = layout.hub_position_m[(i + 1) % kNumRotors];
    EXPECT_NEAR(std::acos(p.dot(next) / (0.25 * 0.25)), DegToRad(60.0), 1e-9);
    EXPECT_EQ(layout.spin_direction[i], i % 2 == 0 ? 1 : -1);
    // Tangential component alternates with the spin.
    const Eigen::Vector3d tangent = Eigen::Vector3d::UnitZ().cross(p).normalized();
    EXPECT_NEAR(n.dot(tangent), -layout.spin_direction[i] * std::sin(DegToRad(30.0)), 1e-12);
  }
}

TEST(AllocationTest, EqualThrustsGiveAPureVerticalForce) {
  const Matrix6d a = AllocationMatrix(0.25, DegToRad(30.0), 0.016);
  const Vector6d wrench = a * Vector6d::Constant(2.0);
  EXPECT_NEAR(wrench(2), 12.0 * std::cos(DegToRad(30.0)), 1e-12);
  for (int k : {0, 1, 3, 4, 5}) EXPECT_NEAR(wrench(k), 0.0, 1e-12) << k;
}

TEST(ThrustAllocatorTest, ExactWhenInsideLimits) {
  const Matrix6d a = AllocationMatrix(0.25, DegToRad(30.0), 0.016);
  const ThrustAllocator allocator(a, 10.0);
  WrenchCommand wrench;
  wrench.weight_force_n = {0.0, 0.0, 2.0 * spec::kGravity_m_s2};
  wrench.correction_force_n = {1.0, -0.5, 0.3};
  wrench.torque_n_m = {0.05, -0.02, 0.1};
  const ThrustCommand command = allocator.Allocate(wrench);
  EXPECT_FALSE(command.saturated);
  Vector6d thrust;
  for (int i = 0; i < kNumRotors; ++i) thrust(i) = command.thrust_n[i];
  Vector6d expected;
  expected << wrench.weight_force_n + wrench.correction_force_n, wrench.torque_n_m;
  EXPECT_LT((a * thrust - expected).norm(), 1e-9);
}

TEST(ThrustAllocatorTest, SaturationScalesTranslationAndKeepsTorqueAndWeight) {
  const Matrix6d a = AllocationMatrix(0.25, DegToRad(30.0), 0.016);
  const ThrustAllocator allocator(a, 10.0);
  WrenchCommand wrench;
  wrench.weight_force_n = {0.0, 0.0, 2.0 * spec::kGravity_m_s2};
  wrench.correction_force_n = {60.0, 0.0, 0.0};  // far beyond what the rotors can push sideways
  wrench.torque_n_m = {0.1, 0.0, 0.2};
  const ThrustCommand command = allocator.Allocate(wrench);
  EXPECT_TRUE(command.saturated);
  EXPECT_GT(command.correction_scale, 0.0);
  EXPECT_LT(command.correction_scale, 1.0);
  EXPECT_EQ(command.torque_scale, 1.0);
  EXPECT_EQ(command.weight_scale, 1.0);
  Vector6d thrust;
  for (int i = 0; i < kNumRotors; ++i) {
    EXPECT_GE(command.thrust_n[i], 0.0);
    EXPECT_LE(command.thrust_n[i], 10.0);
    thrust(i) = command.thrust_n[i];
  }
  const Vector6d achieved = a * thrust;
  EXPECT_NEAR(achieved(2), wrench.weight_force_n.z(), 1e-6);
  EXPECT_NEAR(achieved(3), 0.1, 1e-6);
  EXPECT_NEAR(achieved(5), 0.2, 1e-6);
  EXPECT_NEAR(achieved(0), 60.0 * command.correction_scale, 1e-6);
  std::cout << "[ figures  ] max lateral force at hover (+x): " << achieved(0) << " N\n";
}

TEST(ThrustAllocatorTest, TorqueGivesWayOnlyWhenWeightPlusTorqueCannotFit) {
  const Matrix6d a = AllocationMatrix(0.25, DegToRad(30.0), 0.016);
  const ThrustAllocator allocator(a, 10.0);
  WrenchCommand wrench;
  wrench.weight_force_n = {0.0, 0.0, 2.0 * spec::kGravity_m_s2};
  wrench.correction_force_n = {5.0, 0.0, 0.0};
  wrench.torque_n_m = {50.0, 0.0, 0.0};
  const ThrustCommand command = allocator.Allocate(wrench);
  EXPECT_TRUE(command.saturated);
  EXPECT_EQ(command.correction_scale, 0.0);
  EXPECT_GT(command.torque_scale, 0.0);
  EXPECT_LT(command.torque_scale, 1.0);
  for (double t : command.thrust_n) {
    EXPECT_GE(t, 0.0);
    EXPECT_LE(t, 10.0);
  }
}

TEST(HoverPitchRangeTest, NoseDownUpToTheTiltNoseUpToHalfItsTangent) {
  const double weight_n = 2.0 * spec::kGravity_m_s2;
  for (const double tilt_deg : {20.0, 30.0, 40.0}) {
    const Matrix6d a = AllocationMatrix(0.25, DegToRad(tilt_deg), 0.016);
    const PitchRange range = HoverPitchRange(a, 10.0, weight_n, 0.0);
    const double nose_up_limit_deg =
        geometry::RadToDeg(std::atan(std::tan(DegToRad(tilt_deg)) / 2));
    std::cout << "[ figures  ] tilt " << tilt_deg << " deg, no margin: hover pitch "
              << geometry::RadToDeg(range.min_rad) << " .. " << geometry::RadToDeg(range.max_rad)
              << " deg\n";
    // Nose down the idle rotors reach 0 N exactly at pitch = tilt (the pushing pair needs
    // 9.8 N at 30 deg, inside the 10 N limit).
    EXPECT_NEAR(geometry::RadToDeg(range.max_rad), tilt_deg, 1e-6);
    EXPECT_NEAR(geometry::RadToDeg(range.min_rad), -nose_up_limit_deg, 1e-6);
  }
  // A margin narrows the range; too little thrust for level hover gives {0, 0}.
  const Matrix6d a = AllocationMatrix(0.25, DegToRad(30.0), 0.016);
  EXPECT_LT(HoverPitchRange(a, 10.0, weight_n, 0.5).max_rad, DegToRad(30.0));
  const PitchRange none = HoverPitchRange(a, 3.0, weight_n, 0.0);
  EXPECT_EQ(none.min_rad, 0.0);
  EXPECT_EQ(none.max_rad, 0.0);
}

}  // namespace
}  // namespace uavrecon::vehicle
