#include "sim/vehicle/obstacle.h"

#include <numbers>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/spec/defaults.h"

namespace uavrecon::vehicle {
namespace {

using ::testing::HasSubstr;

TEST(ObstacleTest, ConvertsEachAnalyticShape) {
  uavrecon::v1::ObjectSpec object = spec::DefaultMissionSpec().scene().object();
  object.set_shape(uavrecon::v1::CYLINDER);
  ObstacleShape shape = ObstacleFromObjectSpec(object);
  EXPECT_EQ(shape.kind, ObstacleShape::Kind::kCylinder);
  EXPECT_EQ(shape.radius_m, 1.0);
  EXPECT_EQ(shape.height_m, 4.5);

  object.set_shape(uavrecon::v1::CUBOID);
  object.mutable_cuboid()->set_size_x_m(3.0);
  object.mutable_cuboid()->set_yaw_deg(90.0);
  shape = ObstacleFromObjectSpec(object);
  EXPECT_EQ(shape.kind, ObstacleShape::Kind::kBox);
  EXPECT_EQ(shape.size_x_m, 3.0);
  EXPECT_EQ(shape.size_y_m, 2.0);
  EXPECT_EQ(shape.height_m, 4.5);
  EXPECT_DOUBLE_EQ(shape.yaw_rad, std::numbers::pi / 2);

  object.set_shape(uavrecon::v1::DOME);
  shape = ObstacleFromObjectSpec(object);
  EXPECT_EQ(shape.kind, ObstacleShape::Kind::kDome);
  EXPECT_EQ(shape.radius_m, 1.0);
  EXPECT_EQ(shape.wall_height_m, 3.5);

  object.set_shape(uavrecon::v1::MESH);
  shape = ObstacleFromObjectSpec(object);
  EXPECT_EQ(shape.kind, ObstacleShape::Kind::kMesh);
  EXPECT_TRUE(shape.triangle_indices.empty());
  EXPECT_FALSE(ValidateObstacle(shape).ok());  // the world must supply the triangles
}

TEST(ObstacleTest, ValidationNamesTheField) {
  ObstacleShape box;
  box.kind = ObstacleShape::Kind::kBox;
  box.size_x_m = 1.0;
  box.size_y_m = 0.0;
  box.height_m = 1.0;
  EXPECT_THAT(ValidateObstacle(box).message(), HasSubstr("obstacle.size_y_m"));
  ObstacleShape dome;
  dome.kind = ObstacleShape::Kind::kDome;
  dome.radius_m = 1.0;
  dome.wall_height_m = 0.0;  // a plain hemisphere is fine
  EXPECT_TRUE(ValidateObstacle(dome).ok());
  dome.wall_height_m = -1.0;
  EXPECT_THAT(ValidateObstacle(dome).message(), HasSubstr("obstacle.wall_height_m"));
  EXPECT_TRUE(ValidateObstacle(ObstacleShape{}).ok());
}

}  // namespace
}  // namespace uavrecon::vehicle
