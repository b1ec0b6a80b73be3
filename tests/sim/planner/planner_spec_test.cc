// LimitsForRadius (sim/planner/planner_spec.h): the motion limits the planner derives from the
// spec's rates, and the blend window that bounds the setpoint's acceleration.
#include "sim/planner/planner_spec.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "sim/spec/defaults.h"

namespace uavrecon::planner {
namespace {

uavrecon::v1::PlannerSpec Rates(double angular_velocity_rad_s, double vertical_velocity_m_s) {
  uavrecon::v1::PlannerSpec spec = spec::DefaultMissionSpec().planner();
  spec.set_angular_velocity_rad_s(angular_velocity_rad_s);
  spec.set_vertical_velocity_m_s(vertical_velocity_m_s);
  return spec;
}

// The peak acceleration of a smoothstep from rest to `speed_m_s` over `blend_time_s`
// (3 s^2 - 2 s^3 has its steepest slope, 1.5, at s = 1/2).
double PeakBlendAcceleration_m_s2(double speed_m_s, double blend_time_s) { return 1.5 * speed_m_s / blend_time_s; }

TEST(LimitsForRadiusTest, RatesComeFromTheSpecAndTheTangentialSpeedFromTheRadius) {
  const MotionLimits limits = LimitsForRadius(Rates(0.2, 0.25), 4.0);
  EXPECT_DOUBLE_EQ(limits.angular_velocity_rad_s, 0.2);
  EXPECT_DOUBLE_EQ(limits.vertical_velocity_m_s, 0.25);
  EXPECT_DOUBLE_EQ(limits.horizontal_velocity_m_s, 0.8);  // omega * r
  EXPECT_DOUBLE_EQ(limits.yaw_rate_rad_s, 0.2);
  EXPECT_DOUBLE_EQ(limits.pitch_rate_rad_s, 0.2);
}

TEST(LimitsForRadiusTest, BlendWindowKeepsTheAccelerationAtTheBoundForFastMoves) {
  // 0.8 m/s tangential: the window grows to 1.5 * 0.8 / 0.5 = 2.4 s, which puts the peak
  // acceleration exactly at kMaxBlendAcceleration_m_s2.
  const MotionLimits limits = LimitsForRadius(Rates(0.2, 0.2), 4.0);
  EXPECT_DOUBLE_EQ(limits.blend_time_s, 2.4);
  EXPECT_NEAR(PeakBlendAcceleration_m_s2(0.8, limits.blend_time_s), kMaxBlendAcceleration_m_s2, 1e-12);
  // The faster of the two speeds sets it: vertical 1 m/s on a small cylinder.
  const MotionLimits vertical = LimitsForRadius(Rates(0.2, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(vertical.blend_time_s, 3.0);
}

TEST(LimitsForRadiusTest, SlowMovesKeepTheMinimumWindow) {
  const MotionLimits limits = LimitsForRadius(Rates(0.1, 0.1), 1.0);  // 0.1 m/s: 0.3 s would do
  EXPECT_DOUBLE_EQ(limits.blend_time_s, kMinBlendTime_s);
  EXPECT_LT(PeakBlendAcceleration_m_s2(0.1, limits.blend_time_s), kMaxBlendAcceleration_m_s2);
}

TEST(LimitsForRadiusTest, EverySpeedStaysUnderTheAccelerationBound) {
  for (double omega : {0.05, 0.2, 0.5, 1.0}) {
    for (double vz : {0.05, 0.2, 0.5, 2.0}) {
      for (double radius_m : {0.5, 2.0, 4.0, 10.0}) {
        const MotionLimits limits = LimitsForRadius(Rates(omega, vz), radius_m);
        const double fastest_m_s = std::max(limits.horizontal_velocity_m_s, limits.vertical_velocity_m_s);
        EXPECT_LE(PeakBlendAcceleration_m_s2(fastest_m_s, limits.blend_time_s), kMaxBlendAcceleration_m_s2 + 1e-12)
            << "omega " << omega << " vz " << vz << " r " << radius_m;
        EXPECT_GE(limits.blend_time_s, kMinBlendTime_s);
      }
    }
  }
}

}  // namespace
}  // namespace uavrecon::planner
