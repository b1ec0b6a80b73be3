// Internal to sim/vehicle: Bullet collision shapes for an ObstacleShape. Not part of the API
// (it exposes Bullet types); only hexarotor.cc includes it.
#ifndef UAVRECON_SIM_VEHICLE_BULLET_OBSTACLE_H_
#define UAVRECON_SIM_VEHICLE_BULLET_OBSTACLE_H_

#include <btBulletCollisionCommon.h>

#include <memory>
#include <vector>

#include "sim/vehicle/obstacle.h"

namespace uavrecon::vehicle::internal {

// Owns every Bullet object the obstacle's shape refers to.
struct BulletObstacle {
  std::unique_ptr<btTriangleMesh> mesh;                     // kMesh only
  std::vector<std::unique_ptr<btCollisionShape>> children;  // kDome only
  std::unique_ptr<btCollisionShape> shape;                  // null for kNone
  btTransform transform = btTransform::getIdentity();       // shape frame -> world
};

// Requires ValidateObstacle(obstacle).ok().
//   kCylinder: btCylinderShapeZ centred at half height.
//   kBox:      btBoxShape centred at half height, rotated by yaw about z.
//   kDome:     btCompoundShape of a btCylinderShapeZ wall (when wall_height_m > 0) and a
//              btSphereShape centred on top of the wall; the sphere's lower half lies inside
//              the wall (or under the ground), so the union is wall + hemispherical cap.
//   kMesh:     btBvhTriangleMeshShape over a copy of the triangles, identity transform.
// Boxes and cylinders keep their collision margin (set to 5 mm) inside the given dimensions:
// faces are exact, edges rounded by 5 mm.
BulletObstacle MakeBulletObstacle(const ObstacleShape& obstacle);

}  // namespace uavrecon::vehicle::internal

#endif  // UAVRECON_SIM_VEHICLE_BULLET_OBSTACLE_H_
