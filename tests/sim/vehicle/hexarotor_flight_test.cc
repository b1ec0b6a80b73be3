// Closed-loop flight of the hexarotor: hover, tilted hover, step, helix, gusts, determinism.
// Figures marked "[ figures  ]" are copied into docs/vehicle.md.
#include <cmath>
#include <iostream>
#include <memory>
#include <thread>
#include <vector>

#include "gtest/gtest.h"
#include "sim/geometry/angles.h"
#include "sim/vehicle/hexarotor.h"
#include "tests/sim/vehicle/flight_helpers.h"

namespace uavrecon::vehicle {
namespace {

using geometry::DegToRad;
using geometry::RadToDeg;
using testing::DefaultVehicleAt;
using testing::Helix;
using testing::HoldAt;

std::unique_ptr<Hexarotor> MakeVehicle(const uavrecon::v1::VehicleSpec& spec, uint64_t seed = 1) {
  auto vehicle = Hexarotor::Create(spec, ObstacleShape{}, seed);
  EXPECT_TRUE(vehicle.ok()) << vehicle.status();
  return std::move(vehicle).value();
}

int StepsFor(const Hexarotor& vehicle, double duration_s) {
  return static_cast<int>(std::lround(duration_s / vehicle.step_s()));
}

TEST(HexarotorFlightTest, PhysicsStepIsTheSpecRate) {
  auto vehicle = MakeVehicle(DefaultVehicleAt({0, 0, 2}));
  EXPECT_DOUBLE_EQ(vehicle->step_s(), 1.0 / 500.0);
  for (int i = 0; i < 250; ++i) vehicle->Step(HoldAt({0, 0, 2}));
  EXPECT_DOUBLE_EQ(vehicle->state().sim_time_s, 0.5);
  EXPECT_EQ(vehicle->step_count(), 250);
}

TEST(HexarotorFlightTest, HoversWithinOneCentimetre) {
  const Eigen::Vector3d target(0, 0, 2);
  auto vehicle = MakeVehicle(DefaultVehicleAt(target));
  for (int i = 0; i < StepsFor(*vehicle, 5.0); ++i) vehicle->Step(HoldAt(target));
  const VehicleState state = vehicle->state();
  const double error_m = (state.position_m - target).norm();
  std::cout << "[ figures  ] hover from rest at 2 m, error after 5 s: " << error_m * 1000
            << " mm, speed " << state.velocity_m_s.norm() * 1000 << " mm/s, thrusts "
            << state.rotor_thrusts_n[0] << " N, power " << state.energy_j / 5.0 << " W\n";
  EXPECT_LT(error_m, 0.01);
  EXPECT_FALSE(state.saturated);
  // Six rotors hold 2 kg at 30 deg tilt: 2 g / (6 cos 30) = 3.77 N each.
  for (double t : state.rotor_thrusts_n) EXPECT_NEAR(t, 3.774, 0.01);
  // Momentum theory: 6 T^1.5 / (0.6 sqrt(2 rho pi r^2)) = 220 W.
  EXPECT_NEAR(state.energy_j / 5.0, 220.3, 1.0);
}

TEST(HexarotorFlightTest, RecoversHoverFromAnOffsetStart) {
  // Released 42 cm and 30 deg of yaw away from the hover point.
  const Eigen::Vector3d target(0, 0, 2);
  auto vehicle = MakeVehicle(DefaultVehicleAt({0.3, -0.2, 1.8}, 30.0));
  for (int i = 0; i < StepsFor(*vehicle, 5.0); ++i) vehicle->Step(HoldAt(target));
  const VehicleState state = vehicle->state();
  const double error_m = (state.position_m - target).norm();
  const double yaw_error_deg = RadToDeg(std::abs(testing::YawOf(state.orientation)));
  std::cout << "[ figures  ] hover from a 42 cm / 30 deg offset, error after 5 s: "
            << error_m * 1000 << " mm, yaw error " << yaw_error_deg << " deg\n";
  EXPECT_LT(error_m, 0.01);
  EXPECT_LT(yaw_error_deg, 0.1);
}

struct TiltCase {
  double rotor_tilt_deg;
  double pitch_deg;
};

class TiltedHoverTest : public ::testing::TestWithParam<TiltCase> {};

// Holds a pitched attitude at a fixed position, which an under-actuated vehicle cannot do.
TEST_P(TiltedHoverTest, HoldsPitchAtAFixedPosition) {
  const TiltCase param = GetParam();
  const double pitch_rad = DegToRad(param.pitch_deg);
  const Eigen::Vector3d target(1, -2, 3);
  uavrecon::v1::VehicleSpec spec = DefaultVehicleAt(target, 40.0);
  spec.set_rotor_tilt_deg(param.rotor_tilt_deg);
  auto vehicle = MakeVehicle(spec);
  ASSERT_GT(vehicle->hover_pitch_range().max_rad, pitch_rad);
  const geometry::PoseSetpoint setpoint = HoldAt(target, DegToRad(40.0), pitch_rad);
  for (int i = 0; i < StepsFor(*vehicle, 5.0); ++i) vehicle->Step(setpoint);
  const VehicleState before = vehicle->state();
  const double window_s = 5.0;
  double max_speed_m_s = 0.0;
  bool saturated = false;
  for (int i = 0; i < StepsFor(*vehicle, window_s); ++i) {
    vehicle->Step(setpoint);
    max_speed_m_s = std::max(max_speed_m_s, vehicle->state().velocity_m_s.norm());
    saturated |= vehicle->state().saturated;
  }
  const VehicleState after = vehicle->state();
  const double drift_m_s = (after.position_m - before.position_m).norm() / window_s;
  const double attitude_error_deg =
      RadToDeg(testing::AttitudeErrorRad(after.orientation, setpoint));
  std::cout << "[ figures  ] tilt " << param.rotor_tilt_deg << " deg, pitch " << param.pitch_deg
            << " deg: drift " << drift_m_s * 1000 << " mm/s, max speed " << max_speed_m_s * 1000
            << " mm/s, position error " << (after.position_m - target).norm() * 1000
            << " mm, attitude error " << attitude_error_deg << " deg\n";
  EXPECT_LT(drift_m_s, 0.01);
  EXPECT_LT(max_speed_m_s, 0.01);
  EXPECT_LT((after.position_m - target).norm(), 0.01);
  EXPECT_LT(attitude_error_deg, 0.1);
  EXPECT_FALSE(saturated);
  EXPECT_FALSE(after.pitch_limited);
}

INSTANTIATE_TEST_SUITE_P(Pitches, TiltedHoverTest,
                         ::testing::Values(TiltCase{30.0, 10.0}, TiltCase{30.0, 25.0},
                                           TiltCase{40.0, 30.0}));

// The alternating layout hovers nose-down up to about its rotor tilt and nose-up only to about
// atan(tan(tilt) / 2) (allocation.h). With 5% thrust margin the default vehicle cannot hold
// 30 deg; the setpoint is clamped and reported, and the vehicle keeps height and attitude.
TEST(HexarotorFlightTest, PitchBeyondTheHoverRangeIsClampedAndReported) {
  const Eigen::Vector3d target(0, 0, 3);
  auto vehicle = MakeVehicle(DefaultVehicleAt(target));
  const PitchRange range = vehicle->hover_pitch_range();
  std::cout << "[ figures  ] hover pitch range at 30 deg tilt, 5% thrust margin: "
            << RadToDeg(range.min_rad) << " .. " << RadToDeg(range.max_rad) << " deg\n";
  EXPECT_GT(RadToDeg(range.max_rad), 25.0);
  EXPECT_LT(RadToDeg(range.max_rad), 30.0);
  EXPECT_LT(RadToDeg(range.min_rad), -10.0);
  EXPECT_GT(RadToDeg(range.min_rad), -16.2);  // atan(tan(30 deg) / 2)
  for (const double pitch_deg : {30.0, -30.0}) {
    const geometry::PoseSetpoint setpoint = HoldAt(target, 0.0, DegToRad(pitch_deg));
    for (int i = 0; i < StepsFor(*vehicle, 5.0); ++i) vehicle->Step(setpoint);
    const VehicleState state = vehicle->state();
    const double clamped_rad = pitch_deg > 0 ? range.max_rad : range.min_rad;
    EXPECT_TRUE(state.pitch_limited);
    EXPECT_LT((state.position_m - target).norm(), 0.01) << pitch_deg;
    EXPECT_LT(
        RadToDeg(testing::AttitudeErrorRad(state.orientation, HoldAt(target, 0.0, clamped_rad))),
        0.1)
        << pitch_deg;
  }
}

TEST(HexarotorFlightTest, LateralStepSettlesWithinThreeSeconds) {
  const Eigen::Vector3d start(0, 0, 2);
  const Eigen::Vector3d goal(1, 0, 2);
  auto vehicle = MakeVehicle(DefaultVehicleAt(start));
  double max_x_m = 0.0;
  double settled_at_s = 0.0;  // last time the error was outside 2% of the step
  double max_altitude_error_m = 0.0;
  double max_attitude_error_deg = 0.0;
  const geometry::PoseSetpoint setpoint = HoldAt(goal);
  for (int i = 0; i < StepsFor(*vehicle, 6.0); ++i) {
    vehicle->Step(setpoint);
    const VehicleState state = vehicle->state();
    max_x_m = std::max(max_x_m, state.position_m.x());
    if ((state.position_m - goal).norm() > 0.02) settled_at_s = state.sim_time_s;
    max_altitude_error_m = std::max(max_altitude_error_m, std::abs(state.position_m.z() - 2.0));
    max_attitude_error_deg = std::max(
        max_attitude_error_deg, RadToDeg(testing::AttitudeErrorRad(state.orientation, setpoint)));
  }
  const double overshoot = max_x_m - 1.0;
  std::cout << "[ figures  ] 1 m step: overshoot " << overshoot * 100 << " %, 2% settling "
            << settled_at_s << " s, max altitude error " << max_altitude_error_m * 1000
            << " mm, max attitude error " << max_attitude_error_deg << " deg\n";
  EXPECT_LT(overshoot, 0.20);
  EXPECT_LT(settled_at_s, 3.0);
  EXPECT_LT(max_attitude_error_deg, 1.0);  // it translates without tilting
}

struct HelixErrors {
  double rms_position_m = 0.0;
  double max_position_m = 0.0;
  double rms_heading_deg = 0.0;
  double max_heading_deg = 0.0;
  std::vector<VehicleState> trajectory;
};

HelixErrors FlyHelix(const uavrecon::v1::VehicleSpec& base_spec, uint64_t seed, double duration_s) {
  const Helix helix;
  const geometry::PoseSetpoint start = helix.At(0.0);
  uavrecon::v1::VehicleSpec spec = base_spec;
  spec.mutable_start_pose()->mutable_position_m()->set_x(start.position_m.x());
  spec.mutable_start_pose()->mutable_position_m()->set_y(start.position_m.y());
  spec.mutable_start_pose()->mutable_position_m()->set_z(start.position_m.z());
  spec.mutable_start_pose()->set_yaw_deg(RadToDeg(start.yaw_rad));
  auto vehicle = MakeVehicle(spec, seed);
  HelixErrors errors;
  double sum_position = 0.0, sum_heading = 0.0;
  int samples = 0;
  for (int i = 0; i < StepsFor(*vehicle, duration_s); ++i) {
    // The setpoint for the step from t to t + dt is the reference at t.
    const geometry::PoseSetpoint setpoint = helix.At(vehicle->state().sim_time_s);
    vehicle->Step(setpoint);
    const VehicleState state = vehicle->state();
    errors.trajectory.push_back(state);
    if (state.sim_time_s <= 1.0) continue;
    const geometry::PoseSetpoint reference = helix.At(state.sim_time_s);
    const double position_m = (state.position_m - reference.position_m).norm();
    const double heading_deg = std::abs(
        RadToDeg(geometry::WrapToPi(testing::YawOf(state.orientation) - reference.yaw_rad)));
    sum_position += position_m * position_m;
    sum_heading += heading_deg * heading_deg;
    errors.max_position_m = std::max(errors.max_position_m, position_m);
    errors.max_heading_deg = std::max(errors.max_heading_deg, heading_deg);
    ++samples;
  }
  errors.rms_position_m = std::sqrt(sum_position / samples);
  errors.rms_heading_deg = std::sqrt(sum_heading / samples);
  return errors;
}

TEST(HexarotorFlightTest, TracksTheReferenceHelix) {
  const HelixErrors errors = FlyHelix(DefaultVehicleAt({0, 0, 0}), 1, 31.4);
  std::cout << "[ figures  ] helix (no wind): RMS position " << errors.rms_position_m * 1000
            << " mm, max " << errors.max_position_m * 1000 << " mm; RMS heading "
            << errors.rms_heading_deg << " deg, max " << errors.max_heading_deg << " deg\n";
  EXPECT_LT(errors.rms_position_m, 0.05);
  EXPECT_LT(errors.rms_heading_deg, 2.0);
  EXPECT_LT(errors.max_heading_deg, 2.0);
}

uavrecon::v1::VehicleSpec GustySpec() {
  uavrecon::v1::VehicleSpec spec = DefaultVehicleAt({0, 0, 0});
  spec.mutable_wind()->mutable_constant_velocity_m_s()->set_x(2.0);
  spec.mutable_wind()->set_gust_stddev_m_s(3.0);
  spec.mutable_wind()->set_gust_time_constant_s(0.5);
  return spec;
}

TEST(HexarotorFlightTest, GustsRaiseTheHelixErrorWithinBounds) {
  const HelixErrors calm = FlyHelix(DefaultVehicleAt({0, 0, 0}), 7, 31.4);
  const HelixErrors gusty = FlyHelix(GustySpec(), 7, 31.4);
  double max_wind_m_s = 0.0;
  for (const VehicleState& s : gusty.trajectory) {
    max_wind_m_s = std::max(max_wind_m_s, s.wind_velocity_m_s.norm());
  }
  std::cout << "[ figures  ] helix with 2 m/s wind + 3 m/s gusts (tau 0.5 s, max wind "
            << max_wind_m_s << " m/s): RMS position " << gusty.rms_position_m * 1000 << " mm, max "
            << gusty.max_position_m * 1000 << " mm; RMS heading " << gusty.rms_heading_deg
            << " deg\n";
  EXPECT_GT(gusty.rms_position_m, calm.rms_position_m);
  EXPECT_LT(gusty.max_position_m, 0.15);
  EXPECT_GT(max_wind_m_s, 5.0);
}

bool SameTrajectory(const std::vector<VehicleState>& a, const std::vector<VehicleState>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].position_m != b[i].position_m || a[i].velocity_m_s != b[i].velocity_m_s ||
        a[i].orientation.coeffs() != b[i].orientation.coeffs() ||
        a[i].rotor_thrusts_n != b[i].rotor_thrusts_n || a[i].energy_j != b[i].energy_j) {
      return false;
    }
  }
  return true;
}

TEST(HexarotorFlightTest, SeededGustsAreBitIdenticalAcrossRunsAndThreads) {
  const HelixErrors first = FlyHelix(GustySpec(), 42, 5.0);
  const HelixErrors second = FlyHelix(GustySpec(), 42, 5.0);
  EXPECT_TRUE(SameTrajectory(first.trajectory, second.trajectory));
  // Two vehicles in two threads at once give the same bytes as the sequential run.
  HelixErrors threaded[2];
  std::thread a([&] { threaded[0] = FlyHelix(GustySpec(), 42, 5.0); });
  std::thread b([&] { threaded[1] = FlyHelix(GustySpec(), 42, 5.0); });
  a.join();
  b.join();
  EXPECT_TRUE(SameTrajectory(first.trajectory, threaded[0].trajectory));
  EXPECT_TRUE(SameTrajectory(first.trajectory, threaded[1].trajectory));
  // Another seed gives other gusts.
  const HelixErrors other = FlyHelix(GustySpec(), 43, 5.0);
  EXPECT_FALSE(SameTrajectory(first.trajectory, other.trajectory));
}

TEST(HexarotorFlightTest, PathLengthAndEnergyAccumulate) {
  auto vehicle = MakeVehicle(DefaultVehicleAt({0, 0, 2}));
  for (int i = 0; i < StepsFor(*vehicle, 8.0); ++i) vehicle->Step(HoldAt({3, 4, 2}));
  const VehicleState state = vehicle->state();
  EXPECT_NEAR((state.position_m - Eigen::Vector3d(3, 4, 2)).norm(), 0.0, 0.01);
  EXPECT_GE(state.path_length_m, 5.0 - 0.01);
  EXPECT_LT(state.path_length_m, 5.0 * 1.2);  // overshoot below 20% adds little
  EXPECT_GT(state.energy_j, 8.0 * 200.0);
}

}  // namespace
}  // namespace uavrecon::vehicle
