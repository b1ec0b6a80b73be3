// Collisions with the object, ground contact, and the errors Create reports.
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/geometry/angles.h"
#include "sim/spec/defaults.h"
#include "sim/vehicle/hexarotor.h"
#include "tests/sim/vehicle/flight_helpers.h"

namespace uavrecon::vehicle {
namespace {

using testing::DefaultVehicleAt;
using ::testing::HasSubstr;
using testing::HoldAt;

ObstacleShape DefaultCylinder() {
  return ObstacleFromObjectSpec(spec::DefaultMissionSpec().scene().object());
}

// Flies a setpoint moving from `from` along `direction` at `speed_m_s` (with velocity
// feed-forward) until the first collision or `max_time_s`. Returns the vehicle.
std::unique_ptr<Hexarotor> FlyTowards(const ObstacleShape& obstacle, const Eigen::Vector3d& from,
                                      const Eigen::Vector3d& direction, double speed_m_s,
                                      double max_time_s, double* first_touch_time_s,
                                      double touch_distance_m,
                                      const Eigen::Vector3d& touch_reference) {
  auto created = Hexarotor::Create(DefaultVehicleAt(from), obstacle, 1);
  EXPECT_TRUE(created.ok()) << created.status();
  std::unique_ptr<Hexarotor> vehicle = std::move(created).value();
  *first_touch_time_s = -1.0;
  while (vehicle->state().sim_time_s < max_time_s && vehicle->collisions().empty()) {
    const double t = vehicle->state().sim_time_s;
    geometry::PoseSetpoint setpoint = HoldAt(from + speed_m_s * t * direction);
    setpoint.velocity_m_s = speed_m_s * direction;
    // Geometric check on the true state before the step, to compare with Bullet's event.
    const Eigen::Vector3d p = vehicle->state().position_m;
    Eigen::Vector3d offset = p - touch_reference;
    offset = offset - offset.dot(direction) * direction;  // lateral offset (should be ~0)
    const double along_m = (p - touch_reference).dot(-direction);
    if (*first_touch_time_s < 0 && along_m <= touch_distance_m) *first_touch_time_s = t;
    vehicle->Step(setpoint);
  }
  return vehicle;
}

TEST(HexarotorCollisionTest, FlyingIntoTheCylinderRaisesAnEventAtItsSurface) {
  // Default object: cylinder of radius 1 m, height 4.5 m. Approach along -x at 1.5 m height.
  const ObstacleShape cylinder = DefaultCylinder();
  ASSERT_EQ(cylinder.kind, ObstacleShape::Kind::kCylinder);
  double touch_s = 0.0;
  auto vehicle =
      FlyTowards(cylinder, {4, 0, 1.5}, {-1, 0, 0}, 0.5, 20.0, &touch_s, 1.0 + 0.4, {0, 0, 1.5});
  ASSERT_EQ(vehicle->collisions().size(), 1u);
  const CollisionEvent& event = vehicle->collisions().front();
  const double surface_distance_m =
      std::hypot(event.contact_point_m.x(), event.contact_point_m.y());
  std::cout << "[ figures  ] cylinder collision at t = " << event.sim_time_s
            << " s (geometric touch " << touch_s << " s, nominal " << (4.0 - 1.4) / 0.5
            << " s), contact point " << event.contact_point_m.transpose() << ", |xy| "
            << surface_distance_m << " m, penetration " << event.penetration_m * 1000 << " mm\n";
  EXPECT_NEAR(surface_distance_m, 1.0, 0.02);
  EXPECT_NEAR(event.contact_point_m.x(), 1.0, 0.02);
  EXPECT_NEAR(event.contact_point_m.y(), 0.0, 0.02);
  EXPECT_NEAR(event.contact_point_m.z(), 1.5, 0.03);
  // The vehicle centre is one collision radius from the contact point.
  EXPECT_NEAR((event.vehicle_position_m - event.contact_point_m).norm(), 0.4, 0.01);
  // Bullet's detection agrees with the geometric touch of the true trajectory within 2 steps,
  // and the vehicle followed the moving setpoint (nominal 5.2 s) closely.
  EXPECT_NEAR(event.sim_time_s, touch_s, 2.0 / 500.0 + 1e-9);
  EXPECT_NEAR(event.sim_time_s, 5.2, 0.1);
}

TEST(HexarotorCollisionTest, YawedBoxEdgeIsHit) {
  ObstacleShape box;
  box.kind = ObstacleShape::Kind::kBox;
  box.size_x_m = 2.0;
  box.size_y_m = 2.0;
  box.height_m = 3.0;
  box.yaw_rad = std::numbers::pi / 4;  // a vertical edge points along +x at x = sqrt(2)
  double touch_s = 0.0;
  auto vehicle = FlyTowards(box, {4, 0, 1.5}, {-1, 0, 0}, 0.5, 20.0, &touch_s, std::sqrt(2.0) + 0.4,
                            {0, 0, 1.5});
  ASSERT_EQ(vehicle->collisions().size(), 1u);
  const CollisionEvent& event = vehicle->collisions().front();
  std::cout << "[ figures  ] yawed box collision at " << event.contact_point_m.transpose()
            << ", t = " << event.sim_time_s << " s (geometric " << touch_s << " s)\n";
  // Bullet rounds box edges by the 5 mm margin: the edge sits 2 mm inside the sharp corner,
  // which the vehicle reaches 4 ms (2 steps) after the geometric touch of the sharp box.
  EXPECT_NEAR(event.contact_point_m.x(), std::sqrt(2.0), 0.005);
  EXPECT_NEAR(event.contact_point_m.y(), 0.0, 0.005);
  EXPECT_NEAR(event.sim_time_s, touch_s, 4.0 / 500.0 + 1e-9);
}

TEST(HexarotorCollisionTest, DomeCapIsHitFromAbove) {
  uavrecon::v1::ObjectSpec object = spec::DefaultMissionSpec().scene().object();
  object.set_shape(uavrecon::v1::DOME);  // wall 3.5 m + cap of radius 1 m: top at 4.5 m
  const ObstacleShape dome = ObstacleFromObjectSpec(object);
  double touch_s = 0.0;
  auto vehicle = FlyTowards(dome, {0, 0, 6}, {0, 0, -1}, 0.5, 20.0, &touch_s, 4.5 + 0.4, {0, 0, 0});
  ASSERT_EQ(vehicle->collisions().size(), 1u);
  const CollisionEvent& event = vehicle->collisions().front();
  std::cout << "[ figures  ] dome collision at " << event.contact_point_m.transpose()
            << ", t = " << event.sim_time_s << " s (geometric " << touch_s << " s)\n";
  EXPECT_NEAR(event.contact_point_m.z(), 4.5, 0.02);
  EXPECT_NEAR(std::hypot(event.contact_point_m.x(), event.contact_point_m.y()), 0.0, 0.02);
  EXPECT_NEAR(event.sim_time_s, touch_s, 2.0 / 500.0 + 1e-9);
}

TEST(HexarotorCollisionTest, TriangleMeshIsHit) {
  // A closed 2 m cube standing on the ground, as 12 triangles.
  ObstacleShape mesh;
  mesh.kind = ObstacleShape::Kind::kMesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back(i & 1 ? 1.f : -1.f, i & 2 ? 1.f : -1.f, i & 4 ? 2.f : 0.f);
  }
  mesh.triangle_indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                           2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  double touch_s = 0.0;
  auto vehicle =
      FlyTowards(mesh, {4, 0.3, 1.2}, {-1, 0, 0}, 0.5, 20.0, &touch_s, 1.0 + 0.4, {0, 0.3, 1.2});
  ASSERT_EQ(vehicle->collisions().size(), 1u);
  const CollisionEvent& event = vehicle->collisions().front();
  std::cout << "[ figures  ] mesh collision at " << event.contact_point_m.transpose()
            << ", t = " << event.sim_time_s << " s (geometric " << touch_s << " s)\n";
  EXPECT_NEAR(event.contact_point_m.x(), 1.0, 0.02);
  EXPECT_NEAR(event.contact_point_m.y(), 0.3, 0.02);
  EXPECT_NEAR(event.contact_point_m.z(), 1.2, 0.02);
  EXPECT_NEAR(event.sim_time_s, touch_s, 2.0 / 500.0 + 1e-9);
}

TEST(HexarotorCollisionTest, GroundContactAtStartAndLandingIsNotACollision) {
  // The default start: on the ground at (4, 0, 0), facing the default cylinder.
  const uavrecon::v1::VehicleSpec spec = spec::DefaultMissionSpec().vehicle();
  auto created = Hexarotor::Create(spec, DefaultCylinder(), 1);
  ASSERT_TRUE(created.ok()) << created.status();
  Hexarotor& vehicle = **created;
  const VehicleState start = vehicle.state();
  EXPECT_NEAR(start.position_m.z(), 0.4, 1e-6);  // body centre one collision radius up (float)
  EXPECT_NEAR(start.position_m.x(), 4.0, 1e-6);
  EXPECT_NEAR(geometry::RadToDeg(testing::YawOf(start.orientation)), 180.0, 1e-6);
  // Rest on the ground for 1 s with idle rotors commanded to stay put.
  for (int i = 0; i < 500; ++i) vehicle.Step(HoldAt({4, 0, 0.4}, std::numbers::pi));
  EXPECT_TRUE(vehicle.state().ground_contact);
  EXPECT_NEAR(vehicle.state().position_m.z(), 0.4, 0.005);
  // Take off to 2 m, then land again.
  for (int i = 0; i < 2500; ++i) vehicle.Step(HoldAt({4, 0, 2}, std::numbers::pi));
  EXPECT_FALSE(vehicle.state().ground_contact);
  EXPECT_NEAR(vehicle.state().position_m.z(), 2.0, 0.01);
  for (int i = 0; i < 3000; ++i) vehicle.Step(HoldAt({4, 0, 0.3}, std::numbers::pi));
  EXPECT_TRUE(vehicle.state().ground_contact);
  EXPECT_NEAR(vehicle.state().position_m.z(), 0.4, 0.01);
  EXPECT_TRUE(vehicle.collisions().empty());
}

TEST(HexarotorCreateTest, RejectsInvalidSpecsWithTheFieldName) {
  const uavrecon::v1::VehicleSpec good = DefaultVehicleAt({0, 0, 2});
  struct Case {
    const char* expected;
    void (*mutate)(uavrecon::v1::VehicleSpec*);
  };
  const Case cases[] = {
      {"vehicle.mass_kg", [](uavrecon::v1::VehicleSpec* s) { s->set_mass_kg(0.0); }},
      {"vehicle.inertia_kg_m2.y",
       [](uavrecon::v1::VehicleSpec* s) { s->mutable_inertia_kg_m2()->set_y(NAN); }},
      {"vehicle.physics_rate_hz", [](uavrecon::v1::VehicleSpec* s) { s->set_physics_rate_hz(0); }},
      {"vehicle.rotor_tilt_deg", [](uavrecon::v1::VehicleSpec* s) { s->set_rotor_tilt_deg(0); }},
      {"vehicle.rotor_tilt_deg", [](uavrecon::v1::VehicleSpec* s) { s->set_rotor_tilt_deg(75); }},
      {"vehicle.max_rotor_thrust_n",
       [](uavrecon::v1::VehicleSpec* s) { s->set_max_rotor_thrust_n(3.0); }},
      {"vehicle.collision_radius_m",
       [](uavrecon::v1::VehicleSpec* s) { s->set_collision_radius_m(-1); }},
      {"vehicle.rotor_time_constant_s",
       [](uavrecon::v1::VehicleSpec* s) { s->set_rotor_time_constant_s(-0.1); }},
      {"vehicle.wind.gust_time_constant_s",
       [](uavrecon::v1::VehicleSpec* s) {
         s->mutable_wind()->set_gust_stddev_m_s(1.0);
         s->mutable_wind()->set_gust_time_constant_s(0.0);
       }},
      {"vehicle.start_pose.position_m.x",
       [](uavrecon::v1::VehicleSpec* s) {
         s->mutable_start_pose()->mutable_position_m()->set_x(INFINITY);
       }},
  };
  for (const Case& c : cases) {
    uavrecon::v1::VehicleSpec spec = good;
    c.mutate(&spec);
    const auto vehicle = Hexarotor::Create(spec, ObstacleShape{}, 1);
    ASSERT_FALSE(vehicle.ok()) << c.expected;
    EXPECT_EQ(vehicle.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(vehicle.status().message(), HasSubstr(c.expected));
  }
  const auto mass = Hexarotor::Create(
      [&] {
        auto s = good;
        s.set_mass_kg(0.0);
        return s;
      }(),
      ObstacleShape{}, 1);
  // The spec's own rule (spec::ValidateVehicleSpec): one source for Create and validation.
  EXPECT_EQ(mass.status().message(), "vehicle.mass_kg must be in (0, 1000], got 0");
}

// Every number of the spec set to hostile values: Create either refuses with INVALID_ARGUMENT
// or builds a vehicle that flies 0.2 s to a finite state. It never crashes.
TEST(HexarotorCreateTest, SurvivesHostileValuesInEveryField) {
  const uavrecon::v1::VehicleSpec good = DefaultVehicleAt({0, 0, 2});
  std::vector<std::pair<google::protobuf::Message*, const google::protobuf::FieldDescriptor*>>
      fields;
  uavrecon::v1::VehicleSpec spec = good;
  std::vector<google::protobuf::Message*> pending = {&spec};
  while (!pending.empty()) {
    google::protobuf::Message* message = pending.back();
    pending.pop_back();
    const google::protobuf::Descriptor* descriptor = message->GetDescriptor();
    for (int i = 0; i < descriptor->field_count(); ++i) {
      const google::protobuf::FieldDescriptor* field = descriptor->field(i);
      if (field->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE) {
        fields.emplace_back(message, field);
      } else if (field->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) {
        pending.push_back(message->GetReflection()->MutableMessage(message, field));
      }
    }
  }
  EXPECT_GE(fields.size(), 20u);
  const double hostile[] = {NAN, INFINITY, -INFINITY, -1.0, 0.0, 1e-300, 1e30};
  int refused = 0, accepted = 0;
  for (const auto& [message, field] : fields) {
    const double original = message->GetReflection()->GetDouble(*message, field);
    for (const double value : hostile) {
      message->GetReflection()->SetDouble(message, field, value);
      auto vehicle = Hexarotor::Create(spec, ObstacleShape{}, 1);
      if (!vehicle.ok()) {
        EXPECT_EQ(vehicle.status().code(), absl::StatusCode::kInvalidArgument);
        EXPECT_THAT(vehicle.status().message(), HasSubstr("vehicle."));
        ++refused;
        continue;
      }
      ++accepted;
      for (int i = 0; i < 100; ++i) (*vehicle)->Step(HoldAt({0, 0, 2}));
      const VehicleState state = (*vehicle)->state();
      EXPECT_TRUE(state.position_m.allFinite() && state.velocity_m_s.allFinite())
          << field->full_name() << " = " << value;
    }
    message->GetReflection()->SetDouble(message, field, original);
  }
  std::cout << "[ figures  ] hostile spec values: " << refused << " refused, " << accepted
            << " accepted and flown\n";
}

TEST(HexarotorCreateTest, RejectsInvalidObstacles) {
  ObstacleShape cylinder = DefaultCylinder();
  cylinder.radius_m = -1.0;
  auto vehicle = Hexarotor::Create(DefaultVehicleAt({0, 0, 2}), cylinder, 1);
  ASSERT_FALSE(vehicle.ok());
  EXPECT_THAT(vehicle.status().message(), HasSubstr("obstacle.radius_m must be in (0, 10000], got -1"));
  ObstacleShape mesh;
  mesh.kind = ObstacleShape::Kind::kMesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangle_indices = {0, 1, 3};
  vehicle = Hexarotor::Create(DefaultVehicleAt({0, 0, 2}), mesh, 1);
  ASSERT_FALSE(vehicle.ok());
  EXPECT_THAT(vehicle.status().message(), HasSubstr("obstacle.triangle_indices[2] = 3"));
}

}  // namespace
}  // namespace uavrecon::vehicle
