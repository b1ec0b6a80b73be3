// The simulated fully-actuated hexarotor: a Bullet rigid body with six tilted rotors, its pose
// controller, wind, the ground plane and one obstacle (the object to reconstruct).
//
// Model (docs/vehicle.md has the numbers):
//   - Rigid body of spec mass and principal inertia (FLU axes), collision sphere of
//     collision_radius_m, integrated by Bullet (semi-implicit Euler, implicit gyroscopic term)
//     at a fixed step of 1 / physics_rate_hz on the sim clock. Nothing reads the wall clock.
//   - Rotors (allocation.h): thrust T_i in [0, max_rotor_thrust_n] with first-order lag
//     T <- T + (1 - exp(-dt / rotor_time_constant_s)) (T_cmd - T), reaction torque
//     rotor_drag_torque_m * T_i with alternating spin.
//   - Body drag: force -linear_drag_n_s_m (v - wind) in the world frame, torque
//     -angular_drag_n_m_s_rad * omega. Wind = constant + seeded Gauss-Markov gusts (wind.h).
//   - Ground plane z = 0 and the obstacle are static Bullet bodies. A contact (distance
//     <= 0.1 mm) between the vehicle sphere and the obstacle is a CollisionEvent: one per
//     contact episode (it starts when the previous step had no such contact). Contact with the
//     ground (resting at the start, landing) is not a collision.
//   - Start: spec start_pose; position z is the height of the body centre, raised to at least
//     collision_radius_m so the sphere rests on the ground (no separate landing gear). Resting
//     on the ground the rotors start at zero thrust; in the air they start at the thrust that
//     holds the weight at the start attitude (motors already spinning).
//   - Energy: electrical power estimate from momentum theory, per rotor
//     P_i = T_i^1.5 / (figure_of_merit * sqrt(2 rho A)), A = pi r_prop^2, with the constants
//     below; integrated over each step.
//
// Determinism: each Hexarotor owns its Bullet world, solver and random source, and keeps no
// global state (Bullet itself only bumps a few unsynchronised statistics counters that nothing
// reads; docs/vehicle.md), so several may run in different threads; the same spec, obstacle and
// seed give a bit-identical trajectory on one build. Thread-safety: one Hexarotor must not be used
// from two threads at once; const methods may run concurrently with each other.
#ifndef UAVRECON_SIM_VEHICLE_HEXAROTOR_H_
#define UAVRECON_SIM_VEHICLE_HEXAROTOR_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "sim/geometry/setpoint.h"
#include "sim/vehicle/allocation.h"
#include "sim/vehicle/controller.h"
#include "sim/vehicle/obstacle.h"
#include "sim/vehicle/wind.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::vehicle {

// Momentum-theory energy model (hexarotor.h header comment).
inline constexpr double kAirDensity_kg_m3 = 1.225;  // ISA sea level
inline constexpr double kPropellerRadius_m = 0.12;  // 9.5-inch props of a 0.25 m-arm frame
inline constexpr double kFigureOfMerit = 0.6;       // typical small rotor (rotor and motor)
// Share of max_rotor_thrust_n kept free on each rotor when the pitch range is computed.
inline constexpr double kHoverThrustMarginFraction = 0.05;

struct VehicleState {
  double sim_time_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();              // body centre, world
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();            // world
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();   // body -> world
  Eigen::Vector3d angular_velocity_rad_s = Eigen::Vector3d::Zero();  // body (FLU)
  std::array<double, kNumRotors> rotor_thrusts_n{};                  // actual (lagged) thrusts
  // Saturation of the last command (ThrustCommand in allocation.h).
  bool saturated = false;
  double correction_scale = 1.0;
  double torque_scale = 1.0;
  Eigen::Vector3d wind_velocity_m_s = Eigen::Vector3d::Zero();  // at the vehicle, world
  bool pitch_limited = false;   // the last setpoint's pitch was clamped to hover_pitch_range()
  bool ground_contact = false;  // the sphere touched the ground in the last step
  double energy_j = 0.0;        // cumulative electrical energy estimate
  double path_length_m = 0.0;   // cumulative distance travelled by the body centre

  // The body pose in the world (body -> world).
  Eigen::Isometry3d T_world_body() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = position_m;
    T.linear() = orientation.toRotationMatrix();
    return T;
  }
};

struct CollisionEvent {
  double sim_time_s = 0.0;  // sim time of the state in which the contact was found
  Eigen::Vector3d contact_point_m = Eigen::Vector3d::Zero();     // on the obstacle, world
  Eigen::Vector3d vehicle_position_m = Eigen::Vector3d::Zero();  // body centre at sim_time_s
  double penetration_m = 0.0;                                    // >= 0
};

class Hexarotor {
 public:
  // Builds the vehicle at spec.start_pose with its own Bullet world, the ground plane and
  // `obstacle`; `seed` drives the wind gusts. Returns INVALID_ARGUMENT naming the field and value
  // for an invalid spec (non-positive mass, inertia, arm, thrust, radius or rate; negative
  // drag or lag; drag so strong that its time constant is below the step; tilt outside
  // [0, 60] deg or too small for a full-rank allocation; too little thrust to hover; rate
  // outside [1, 100000] Hz; start position or radius beyond 10 km; wind beyond 100 m/s) or
  // obstacle (ValidateObstacle). Never crashes on bad input.
  static absl::StatusOr<std::unique_ptr<Hexarotor>> Create(const uavrecon::v1::VehicleSpec& spec,
                                                           const ObstacleShape& obstacle,
                                                           uint64_t seed,
                                                           const ControllerGains& gains = {});

  // The checks Create makes on the spec alone: the spec's rules for the vehicle section
  // (spec::ValidateVehicleSpec, the same FindSpecProblems applies) and that the rotor layout
  // has a full-rank allocation (not at tilt 0). Thread-safe.
  static absl::Status ValidateSpec(const uavrecon::v1::VehicleSpec& spec);

  ~Hexarotor();
  Hexarotor(const Hexarotor&) = delete;
  Hexarotor& operator=(const Hexarotor&) = delete;

  // Runs the controller on the true state against `setpoint`, updates rotors, drag and wind,
  // and advances the physics by exactly one step of step_s(). A setpoint pitch outside
  // hover_pitch_range() is clamped into it (VehicleState::pitch_limited): beyond it the rotors
  // cannot hold the weight at that attitude, whatever the controller does. Requires every
  // setpoint value to be finite (UAVRECON_CHECK, in every build).
  void Step(const geometry::PoseSetpoint& setpoint);

  VehicleState state() const;
  // Every collision with the obstacle so far, in time order.
  const std::vector<CollisionEvent>& collisions() const { return collisions_; }

  double step_s() const { return step_s_; }
  int64_t step_count() const { return step_count_; }
  const Matrix6d& allocation() const { return allocator_.allocation(); }
  // Pitches the vehicle can hover at with kHoverThrustMarginFraction of the thrust range left
  // on every rotor for control (HoverPitchRange in allocation.h).
  const PitchRange& hover_pitch_range() const { return pitch_range_; }

 private:
  struct Physics;  // Bullet objects, hexarotor.cc

  Hexarotor(const uavrecon::v1::VehicleSpec& spec, const ObstacleShape& obstacle, uint64_t seed,
            const ControllerGains& gains);
  RigidBodyState ReadBody() const;
  void ScanContacts(double detection_time_s, const Eigen::Vector3d& vehicle_position_m);

  uavrecon::v1::VehicleSpec spec_;
  double step_s_;
  double rotor_blend_;  // 1 - exp(-dt / tau)
  double power_per_thrust15_w_;
  ThrustAllocator allocator_;
  PitchRange pitch_range_;
  PoseController controller_;
  GustWind wind_;
  std::unique_ptr<Physics> physics_;
  int64_t step_count_ = 0;
  std::array<double, kNumRotors> thrusts_n_{};
  ThrustCommand last_command_;
  bool pitch_limited_ = false;
  bool ground_contact_ = false;
  bool obstacle_contact_ = false;
  double energy_j_ = 0.0;
  double path_length_m_ = 0.0;
  std::vector<CollisionEvent> collisions_;
};

}  // namespace uavrecon::vehicle

#endif  // UAVRECON_SIM_VEHICLE_HEXAROTOR_H_
