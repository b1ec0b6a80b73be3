#include "sim/vehicle/bullet_obstacle.h"

namespace uavrecon::vehicle::internal {
namespace {

// Bullet's boxes and cylinders keep their margin inside the given size and round their edges
// by it; the default 4 cm would move a box corner 1.7 cm inwards. The vehicle sphere's own
// margin (its radius) keeps GJK robust with a small one here.
constexpr double kConvexMargin_m = 0.005;

}  // namespace

BulletObstacle MakeBulletObstacle(const ObstacleShape& obstacle) {
  BulletObstacle out;
  using Kind = ObstacleShape::Kind;
  switch (obstacle.kind) {
    case Kind::kNone:
      break;
    case Kind::kCylinder:
      out.shape = std::make_unique<btCylinderShapeZ>(
          btVector3(obstacle.radius_m, obstacle.radius_m, 0.5 * obstacle.height_m));
      out.shape->setMargin(kConvexMargin_m);
      out.transform.setOrigin(btVector3(0, 0, 0.5 * obstacle.height_m));
      break;
    case Kind::kBox:
      out.shape = std::make_unique<btBoxShape>(
          btVector3(0.5 * obstacle.size_x_m, 0.5 * obstacle.size_y_m, 0.5 * obstacle.height_m));
      out.shape->setMargin(kConvexMargin_m);
      out.transform.setRotation(btQuaternion(btVector3(0, 0, 1), obstacle.yaw_rad));
      out.transform.setOrigin(btVector3(0, 0, 0.5 * obstacle.height_m));
      break;
    case Kind::kDome: {
      auto compound = std::make_unique<btCompoundShape>();
      const double radius_m = obstacle.radius_m;
      const double wall_m = obstacle.wall_height_m;
      if (wall_m > 0.0) {
        auto wall = std::make_unique<btCylinderShapeZ>(btVector3(radius_m, radius_m, 0.5 * wall_m));
        btTransform at = btTransform::getIdentity();
        at.setOrigin(btVector3(0, 0, 0.5 * wall_m));
        wall->setMargin(kConvexMargin_m);
        compound->addChildShape(at, wall.get());
        out.children.push_back(std::move(wall));
      }
      auto cap = std::make_unique<btSphereShape>(radius_m);
      btTransform at = btTransform::getIdentity();
      at.setOrigin(btVector3(0, 0, wall_m));
      compound->addChildShape(at, cap.get());
      out.children.push_back(std::move(cap));
      out.shape = std::move(compound);
      break;
    }
    case Kind::kMesh: {
      out.mesh = std::make_unique<btTriangleMesh>(/*use32bitIndices=*/true,
                                                  /*use4componentVertices=*/false);
      const auto& v = obstacle.vertices;
      const auto& index = obstacle.triangle_indices;
      for (size_t t = 0; t + 2 < index.size(); t += 3) {
        const Eigen::Vector3f& a = v[index[t]];
        const Eigen::Vector3f& b = v[index[t + 1]];
        const Eigen::Vector3f& c = v[index[t + 2]];
        out.mesh->addTriangle(btVector3(a.x(), a.y(), a.z()), btVector3(b.x(), b.y(), b.z()),
                              btVector3(c.x(), c.y(), c.z()),
                              /*removeDuplicateVertices=*/false);
      }
      out.shape = std::make_unique<btBvhTriangleMeshShape>(out.mesh.get(),
                                                           /*useQuantizedAabbCompression=*/true);
      break;
    }
  }
  return out;
}

}  // namespace uavrecon::vehicle::internal
