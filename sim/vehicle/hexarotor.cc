#include "sim/vehicle/hexarotor.h"

#include <btBulletDynamicsCommon.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "absl/strings/str_format.h"
#include "base/check.h"
#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"
#include "sim/spec/defaults.h"
#include "sim/spec/validate.h"
#include "sim/vehicle/bullet_obstacle.h"

namespace uavrecon::vehicle {
namespace {

using uavrecon::v1::VehicleSpec;

// Contact points closer than this count as touching. Bullet's solver stops an approaching body
// at the surface (speculative contact), so a hit shows up as a distance of about zero, whose
// sign is float rounding; 0.1 mm is far above that and far below any planning clearance.
constexpr double kContactTolerance_m = 1e-4;
// Below this ratio of smallest to largest singular value the allocation counts as singular.
constexpr double kMinAllocationConditioning = 1e-3;

Eigen::Vector3d ToEigen(const uavrecon::v1::Vector3& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d ToEigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btVector3 ToBullet(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }

ControlModel ModelOf(const VehicleSpec& spec) {
  ControlModel model;
  model.mass_kg = spec.mass_kg();
  model.inertia_kg_m2 = ToEigen(spec.inertia_kg_m2());
  model.linear_drag_n_s_m = spec.linear_drag_n_s_m();
  model.angular_drag_n_m_s_rad = spec.angular_drag_n_m_s_rad();
  model.gravity_m_s2 = spec::kGravity_m_s2;
  return model;
}

}  // namespace

// Declaration order is destruction order in reverse: bodies go before the world, the world
// before its dispatcher, broadphase and solver.
struct Hexarotor::Physics {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  btStaticPlaneShape ground_shape{btVector3(0, 0, 1), 0};
  std::unique_ptr<btRigidBody> ground;
  internal::BulletObstacle obstacle_shape;
  std::unique_ptr<btRigidBody> obstacle;
  std::unique_ptr<btSphereShape> vehicle_shape;
  std::unique_ptr<btRigidBody> vehicle;

  ~Physics() {
    if (vehicle) world.removeRigidBody(vehicle.get());
    if (obstacle) world.removeRigidBody(obstacle.get());
    if (ground) world.removeRigidBody(ground.get());
  }
};

absl::Status Hexarotor::ValidateSpec(const VehicleSpec& spec) {
  // The spec's rules (sim/spec/section_rules.cc), then what needs the rotor layout.
  if (absl::Status rules = spec::ValidateVehicleSpec(spec); !rules.ok()) return rules;
  const double tilt_deg = spec.rotor_tilt_deg();
  const double tilt_rad = geometry::DegToRad(tilt_deg);
  const Eigen::JacobiSVD<Matrix6d> svd(
      AllocationMatrix(spec.arm_length_m(), tilt_rad, spec.rotor_drag_torque_m()));
  const double conditioning = svd.singularValues()(5) / svd.singularValues()(0);
  if (!(conditioning > kMinAllocationConditioning)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "vehicle.rotor_tilt_deg = %.10g leaves the rotor allocation without full rank (smallest "
        "/ largest singular value %.3g); the fully-actuated controller needs a tilt > 0",
        tilt_deg, conditioning));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<Hexarotor>> Hexarotor::Create(const VehicleSpec& spec,
                                                             const ObstacleShape& obstacle,
                                                             uint64_t seed,
                                                             const ControllerGains& gains) {
  if (absl::Status status = ValidateSpec(spec); !status.ok()) return status;
  if (absl::Status status = ValidateObstacle(obstacle); !status.ok()) return status;
  return std::unique_ptr<Hexarotor>(new Hexarotor(spec, obstacle, seed, gains));
}

Hexarotor::Hexarotor(const VehicleSpec& spec, const ObstacleShape& obstacle, uint64_t seed,
                     const ControllerGains& gains)
    : spec_(spec),
      step_s_(1.0 / spec.physics_rate_hz()),
      rotor_blend_(spec.rotor_time_constant_s() > 0.0
                       ? -std::expm1(-step_s_ / spec.rotor_time_constant_s())
                       : 1.0),
      power_per_thrust15_w_(1.0 /
                            (kFigureOfMerit * std::sqrt(2.0 * kAirDensity_kg_m3 * std::numbers::pi *
                                                        kPropellerRadius_m * kPropellerRadius_m))),
      allocator_(AllocationMatrix(spec.arm_length_m(), geometry::DegToRad(spec.rotor_tilt_deg()),
                                  spec.rotor_drag_torque_m()),
                 spec.max_rotor_thrust_n()),
      pitch_range_(HoverPitchRange(allocator_.allocation(), spec.max_rotor_thrust_n(),
                                   spec.mass_kg() * spec::kGravity_m_s2,
                                   kHoverThrustMarginFraction * spec.max_rotor_thrust_n())),
      controller_(ModelOf(spec), gains),
      wind_(ToEigen(spec.wind().constant_velocity_m_s()), spec.wind().gust_stddev_m_s(),
            spec.wind().gust_time_constant_s(), seed),
      physics_(std::make_unique<Physics>()) {
  Physics& p = *physics_;
  p.world.setGravity(btVector3(0, 0, -spec::kGravity_m_s2));

  btRigidBody::btRigidBodyConstructionInfo ground_info(0.0, nullptr, &p.ground_shape);
  ground_info.m_restitution = 0.0;
  p.ground = std::make_unique<btRigidBody>(ground_info);
  p.world.addRigidBody(p.ground.get());

  p.obstacle_shape = internal::MakeBulletObstacle(obstacle);
  if (p.obstacle_shape.shape) {
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, p.obstacle_shape.shape.get());
    info.m_startWorldTransform = p.obstacle_shape.transform;
    info.m_restitution = 0.0;
    p.obstacle = std::make_unique<btRigidBody>(info);
    p.world.addRigidBody(p.obstacle.get());
  }

  const double radius_m = spec.collision_radius_m();
  Eigen::Vector3d start_m = ToEigen(spec.start_pose().position_m());
  start_m.z() = std::max(start_m.z(), radius_m);
  const Eigen::Matrix3d start_rotation =
      geometry::BodyRotationFromYawPitch(geometry::DegToRad(spec.start_pose().yaw_deg()),
                                         geometry::DegToRad(spec.start_pose().pitch_deg()));
  const Eigen::Quaterniond q(start_rotation);
  btTransform start = btTransform::getIdentity();
  start.setOrigin(ToBullet(start_m));
  start.setRotation(btQuaternion(q.x(), q.y(), q.z(), q.w()));

  p.vehicle_shape = std::make_unique<btSphereShape>(radius_m);
  btRigidBody::btRigidBodyConstructionInfo info(spec.mass_kg(), nullptr, p.vehicle_shape.get(),
                                                ToBullet(ToEigen(spec.inertia_kg_m2())));
  info.m_startWorldTransform = start;
  info.m_restitution = 0.0;
  info.m_linearDamping = 0.0;  // drag is ours, relative to the wind
  info.m_angularDamping = 0.0;
  p.vehicle = std::make_unique<btRigidBody>(info);
  p.vehicle->setActivationState(DISABLE_DEACTIVATION);
  p.vehicle->setFlags(BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
  p.world.addRigidBody(p.vehicle.get());

  // Airborne start: rotors already hold the weight.
  constexpr double kOnGroundSlack_m = 1e-6;
  if (start_m.z() > radius_m + kOnGroundSlack_m) {
    WrenchCommand hold;
    hold.weight_force_n = start_rotation.transpose() *
                          Eigen::Vector3d(0.0, 0.0, spec.mass_kg() * spec::kGravity_m_s2);
    thrusts_n_ = allocator_.Allocate(hold).thrust_n;
  } else {
    ground_contact_ = true;
  }
}

Hexarotor::~Hexarotor() = default;

RigidBodyState Hexarotor::ReadBody() const {
  const btRigidBody& body = *physics_->vehicle;
  const btTransform& transform = body.getWorldTransform();
  const btQuaternion q = transform.getRotation();
  RigidBodyState state;
  state.position_m = ToEigen(transform.getOrigin());
  state.velocity_m_s = ToEigen(body.getLinearVelocity());
  state.rotation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  state.angular_velocity_rad_s = state.rotation.transpose() * ToEigen(body.getAngularVelocity());
  return state;
}

void Hexarotor::Step(const geometry::PoseSetpoint& requested) {
  UAVRECON_CHECK(requested.position_m.allFinite() && requested.velocity_m_s.allFinite() &&
                 requested.acceleration_m_s2.allFinite() && std::isfinite(requested.yaw_rad) &&
                 std::isfinite(requested.yaw_rate_rad_s) && std::isfinite(requested.pitch_rad));
  geometry::PoseSetpoint setpoint = requested;
  setpoint.pitch_rad = std::clamp(requested.pitch_rad, pitch_range_.min_rad, pitch_range_.max_rad);
  pitch_limited_ = setpoint.pitch_rad != requested.pitch_rad;
  const RigidBodyState body = ReadBody();
  const double time_s = static_cast<double>(step_count_) * step_s_;

  const bool integrate = !last_command_.saturated;
  const WrenchCommand wrench = controller_.Compute(body, setpoint, step_s_, integrate);
  last_command_ = allocator_.Allocate(wrench);

  Vector6d thrusts;
  double power_w = 0.0;
  for (int i = 0; i < kNumRotors; ++i) {
    thrusts_n_[i] += rotor_blend_ * (last_command_.thrust_n[i] - thrusts_n_[i]);
    thrusts(i) = thrusts_n_[i];
    power_w += power_per_thrust15_w_ * thrusts_n_[i] * std::sqrt(thrusts_n_[i]);
  }
  const Vector6d body_wrench = allocator_.allocation() * thrusts;
  const Eigen::Vector3d air_velocity_m_s = body.velocity_m_s - wind_.velocity_m_s();
  const Eigen::Vector3d force_world_n =
      body.rotation * body_wrench.head<3>() - spec_.linear_drag_n_s_m() * air_velocity_m_s;
  const Eigen::Vector3d torque_world_n_m =
      body.rotation *
      (body_wrench.tail<3>() - spec_.angular_drag_n_m_s_rad() * body.angular_velocity_rad_s);

  btRigidBody& vehicle = *physics_->vehicle;
  vehicle.applyCentralForce(ToBullet(force_world_n));
  vehicle.applyTorque(ToBullet(torque_world_n_m));
  // maxSubSteps = 0: exactly one internal step of step_s_, no interpolation or accumulation.
  physics_->world.stepSimulation(step_s_, 0, step_s_);
  wind_.Advance(step_s_);
  ++step_count_;

  energy_j_ += power_w * step_s_;
  path_length_m_ += (ToEigen(vehicle.getWorldTransform().getOrigin()) - body.position_m).norm();
  // Bullet finds contacts before it integrates, so they belong to the state at time_s.
  ScanContacts(time_s, body.position_m);
}

void Hexarotor::ScanContacts(double detection_time_s, const Eigen::Vector3d& vehicle_position_m) {
  const btCollisionObject* vehicle = physics_->vehicle.get();
  const btCollisionObject* obstacle = physics_->obstacle.get();
  const btCollisionObject* ground = physics_->ground.get();
  btDispatcher& dispatcher = *physics_->world.getDispatcher();
  bool touches_ground = false;
  std::optional<CollisionEvent> deepest;
  double deepest_distance_m = 0.0;
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    const bool vehicle_is_a = manifold->getBody0() == vehicle;
    const btCollisionObject* other = vehicle_is_a ? manifold->getBody1() : manifold->getBody0();
    if (!vehicle_is_a && manifold->getBody1() != vehicle) continue;
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      const btManifoldPoint& point = manifold->getContactPoint(c);
      if (point.getDistance() > kContactTolerance_m) continue;
      if (other == ground) {
        touches_ground = true;
      } else if (other == obstacle) {
        const double penetration_m = std::max(0.0, -static_cast<double>(point.getDistance()));
        if (!deepest || point.getDistance() < deepest_distance_m) {
          deepest_distance_m = point.getDistance();
          CollisionEvent event;
          event.sim_time_s = detection_time_s;
          event.contact_point_m =
              ToEigen(vehicle_is_a ? point.getPositionWorldOnB() : point.getPositionWorldOnA());
          event.penetration_m = penetration_m;
          deepest = event;
        }
      }
    }
  }
  ground_contact_ = touches_ground;
  if (deepest && !obstacle_contact_) {
    deepest->vehicle_position_m = vehicle_position_m;
    collisions_.push_back(*deepest);
  }
  obstacle_contact_ = deepest.has_value();
}

VehicleState Hexarotor::state() const {
  const RigidBodyState body = ReadBody();
  VehicleState state;
  state.sim_time_s = static_cast<double>(step_count_) * step_s_;
  state.position_m = body.position_m;
  state.velocity_m_s = body.velocity_m_s;
  state.orientation = Eigen::Quaterniond(body.rotation);
  state.angular_velocity_rad_s = body.angular_velocity_rad_s;
  state.rotor_thrusts_n = thrusts_n_;
  state.saturated = last_command_.saturated;
  state.correction_scale = last_command_.correction_scale;
  state.torque_scale = last_command_.torque_scale;
  state.wind_velocity_m_s = wind_.velocity_m_s();
  state.pitch_limited = pitch_limited_;
  state.ground_contact = ground_contact_;
  state.energy_j = energy_j_;
  state.path_length_m = path_length_m_;
  return state;
}

}  // namespace uavrecon::vehicle
