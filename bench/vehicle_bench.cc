// Physics plus control steps per second of one hexarotor (issue 4 target: >= 200,000 steps/s on
// one core, 400x real time at 500 Hz). Each iteration is one Hexarotor::Step: controller,
// allocation with saturation, rotor lag, drag and wind, one Bullet step and the contact scan.
#include <cmath>
#include <memory>

#include "benchmark/benchmark.h"
#include "sim/spec/defaults.h"
#include "sim/vehicle/hexarotor.h"

namespace uavrecon::vehicle {
namespace {

// Helix at 4 m around the default cylinder with gusts, so contacts pairs, wind and the
// controller all do real work.
void BM_HexarotorStepHelix(benchmark::State& state) {
  const uavrecon::v1::MissionSpec mission = spec::DefaultMissionSpec();
  uavrecon::v1::VehicleSpec spec = mission.vehicle();
  spec.mutable_start_pose()->mutable_position_m()->set_z(2.0);
  spec.mutable_wind()->set_gust_stddev_m_s(1.0);
  auto vehicle =
      Hexarotor::Create(spec, ObstacleFromObjectSpec(mission.scene().object()), mission.seed())
          .value();
  const double dt_s = vehicle->step_s();
  double t_s = 0.0;
  for (auto _ : state) {
    const double angle_rad = 0.2 * t_s;
    geometry::PoseSetpoint setpoint;
    setpoint.position_m = {4.0 * std::cos(angle_rad), 4.0 * std::sin(angle_rad),
                           2.0 + 0.2 * std::fmod(t_s, 10.0)};
    setpoint.velocity_m_s = {-0.8 * std::sin(angle_rad), 0.8 * std::cos(angle_rad), 0.2};
    setpoint.acceleration_m_s2 = {-0.16 * std::cos(angle_rad), -0.16 * std::sin(angle_rad), 0};
    setpoint.yaw_rad = angle_rad + 3.14159265358979;
    setpoint.yaw_rate_rad_s = 0.2;
    vehicle->Step(setpoint);
    t_s += dt_s;
  }
  benchmark::DoNotOptimize(vehicle->state());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HexarotorStepHelix);

// Hovering next to the cylinder's surface: the broadphase pair with the object stays open, so
// the narrow phase (sphere vs cylinder) runs every step.
void BM_HexarotorStepNearObject(benchmark::State& state) {
  const uavrecon::v1::MissionSpec mission = spec::DefaultMissionSpec();
  uavrecon::v1::VehicleSpec spec = mission.vehicle();
  spec.mutable_start_pose()->mutable_position_m()->set_x(1.45);
  spec.mutable_start_pose()->mutable_position_m()->set_z(2.0);
  auto vehicle =
      Hexarotor::Create(spec, ObstacleFromObjectSpec(mission.scene().object()), mission.seed())
          .value();
  geometry::PoseSetpoint setpoint;
  setpoint.position_m = {1.45, 0.0, 2.0};
  setpoint.yaw_rad = 3.14159265358979;
  for (auto _ : state) vehicle->Step(setpoint);
  benchmark::DoNotOptimize(vehicle->state());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HexarotorStepNearObject);

}  // namespace
}  // namespace uavrecon::vehicle

// main: bench/bench_main.cc (portable libm first, then the benchmarks).
