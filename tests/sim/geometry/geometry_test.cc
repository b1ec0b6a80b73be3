#include <cmath>
#include <numbers>

#include "gtest/gtest.h"
#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"

namespace uavrecon::geometry {
namespace {

TEST(AnglesTest, WrapToPiCoversBothSidesOfTheCut) {
  EXPECT_NEAR(WrapToPi(3 * std::numbers::pi / 2), -std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(WrapToPi(-3 * std::numbers::pi / 2), std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(WrapToPi(std::numbers::pi), -std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapToPi(0.25), 0.25, 1e-12);
  EXPECT_NEAR(WrapToPi(0.25 + 8 * std::numbers::pi), 0.25, 1e-9);
}

TEST(PoseTest, PositivePitchLooksDown) {
  const Eigen::Vector3d forward =
      BodyRotationFromYawPitch(0.0, DegToRad(10.0)) * Eigen::Vector3d::UnitX();
  EXPECT_LT(forward.z(), 0.0);
  EXPECT_NEAR(forward.z(), -std::sin(DegToRad(10.0)), 1e-12);
}

TEST(PoseTest, YawFacingAxisPointsBodyXAtTheAxis) {
  const Eigen::Vector3d position(4.0, 0.0, 2.0);
  const Eigen::Vector3d forward =
      BodyRotationFromYawPitch(YawFacingAxis(position), 0.0) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(forward.x(), -1.0, 1e-12);
  EXPECT_NEAR(forward.y(), 0.0, 1e-12);
}

TEST(PoseTest, OpticalAxesMapToBodyAxes) {
  const Eigen::Matrix3d r = RotationBodyFromOptical();
  EXPECT_TRUE((r * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE((r * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE((r * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
}

}  // namespace
}  // namespace uavrecon::geometry
