// The object the vehicle may collide with, as the vehicle module needs it: an analytic shape
// or a triangle mesh in world coordinates (world z-up, object axis at the origin, standing on
// the ground plane z = 0).
//
// ObstacleFromObjectSpec converts the analytic shapes of a spec; the world module provides
// mesh triangles (ObjectSpec MESH gives a kMesh shape without triangles, to be filled in).
// ValidateObstacle is what Hexarotor::Create checks. Both are pure and thread-safe.
#ifndef UAVRECON_SIM_VEHICLE_OBSTACLE_H_
#define UAVRECON_SIM_VEHICLE_OBSTACLE_H_

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::vehicle {

struct ObstacleShape {
  enum class Kind {
    kNone,      // no object (open field); only the ground plane remains
    kCylinder,  // upright cylinder, axis = world z, base on z = 0
    kBox,       // upright box centred on the z axis, base on z = 0, rotated by yaw_rad
    kDome,      // cylinder wall of wall_height_m under a hemisphere of radius_m
    kMesh,      // triangles in world coordinates
  };
  Kind kind = Kind::kNone;
  double radius_m = 0.0;                   // kCylinder, kDome
  double height_m = 0.0;                   // kCylinder, kBox
  double wall_height_m = 0.0;              // kDome: the cap's top is at wall_height_m + radius_m
  double size_x_m = 0.0;                   // kBox, along its own x before the yaw
  double size_y_m = 0.0;                   // kBox
  double yaw_rad = 0.0;                    // kBox, about world z
  std::vector<Eigen::Vector3f> vertices;   // kMesh, world coordinates in metres
  std::vector<uint32_t> triangle_indices;  // kMesh, three per triangle, into `vertices`
};

// The analytic shape of `object` (CYLINDER, CUBOID, DOME). MESH gives Kind::kMesh with no
// triangles (the world module loads and places the file); UNSPECIFIED gives Kind::kNone.
// Values are copied as they are; ValidateObstacle reports bad ones.
ObstacleShape ObstacleFromObjectSpec(const uavrecon::v1::ObjectSpec& object);

// OK, or INVALID_ARGUMENT naming the bad field: sizes that are not in (0, 10 km] (a dome wall
// may be 0), a non-finite yaw, a mesh without triangles, an index count that is not a multiple
// of 3, an index out of range, a vertex coordinate that is not finite or beyond 10 km.
absl::Status ValidateObstacle(const ObstacleShape& obstacle);

}  // namespace uavrecon::vehicle

#endif  // UAVRECON_SIM_VEHICLE_OBSTACLE_H_
