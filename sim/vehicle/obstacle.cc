#include "sim/vehicle/obstacle.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "sim/geometry/angles.h"

namespace uavrecon::vehicle {
namespace {

// Sizes and coordinates beyond 10 km would only strain Bullet's single-precision world.
constexpr double kMaxSize_m = 10000.0;

absl::Status CheckPositive(const char* field, double value) {
  if (value > 0.0 && value <= kMaxSize_m) return absl::OkStatus();  // false for NaN
  return absl::InvalidArgumentError(
      absl::StrFormat("obstacle.%s must be in (0, %g], got %.10g", field, kMaxSize_m, value));
}

}  // namespace

ObstacleShape ObstacleFromObjectSpec(const uavrecon::v1::ObjectSpec& object) {
  ObstacleShape shape;
  switch (object.shape()) {
    case uavrecon::v1::CYLINDER:
      shape.kind = ObstacleShape::Kind::kCylinder;
      shape.radius_m = object.cylinder().radius_m();
      shape.height_m = object.cylinder().height_m();
      break;
    case uavrecon::v1::CUBOID:
      shape.kind = ObstacleShape::Kind::kBox;
      shape.size_x_m = object.cuboid().size_x_m();
      shape.size_y_m = object.cuboid().size_y_m();
      shape.height_m = object.cuboid().height_m();
      shape.yaw_rad = geometry::DegToRad(object.cuboid().yaw_deg());
      break;
    case uavrecon::v1::DOME:
      shape.kind = ObstacleShape::Kind::kDome;
      shape.radius_m = object.dome().radius_m();
      shape.wall_height_m = object.dome().wall_height_m();
      break;
    case uavrecon::v1::MESH:
      shape.kind = ObstacleShape::Kind::kMesh;
      break;
    default:
      shape.kind = ObstacleShape::Kind::kNone;
      break;
  }
  return shape;
}

absl::Status ValidateObstacle(const ObstacleShape& obstacle) {
  switch (obstacle.kind) {
    case ObstacleShape::Kind::kNone:
      return absl::OkStatus();
    case ObstacleShape::Kind::kCylinder:
      if (auto status = CheckPositive("radius_m", obstacle.radius_m); !status.ok()) return status;
      return CheckPositive("height_m", obstacle.height_m);
    case ObstacleShape::Kind::kBox:
      if (auto status = CheckPositive("size_x_m", obstacle.size_x_m); !status.ok()) return status;
      if (auto status = CheckPositive("size_y_m", obstacle.size_y_m); !status.ok()) return status;
      if (auto status = CheckPositive("height_m", obstacle.height_m); !status.ok()) return status;
      if (!std::isfinite(obstacle.yaw_rad)) {
        return absl::InvalidArgumentError("obstacle.yaw_rad must be finite");
      }
      return absl::OkStatus();
    case ObstacleShape::Kind::kDome:
      if (auto status = CheckPositive("radius_m", obstacle.radius_m); !status.ok()) return status;
      // A zero wall is a plain hemisphere.
      if (!(obstacle.wall_height_m >= 0.0 && obstacle.wall_height_m <= kMaxSize_m)) {
        return absl::InvalidArgumentError(
            absl::StrFormat("obstacle.wall_height_m must be in [0, %g], got %.10g", kMaxSize_m,
                            obstacle.wall_height_m));
      }
      return absl::OkStatus();
    case ObstacleShape::Kind::kMesh: {
      const size_t num_indices = obstacle.triangle_indices.size();
      if (num_indices == 0 || num_indices % 3 != 0) {
        return absl::InvalidArgumentError(absl::StrCat(
            "obstacle.triangle_indices must hold a positive multiple of 3 indices, got ",
            num_indices));
      }
      for (size_t i = 0; i < num_indices; ++i) {
        if (obstacle.triangle_indices[i] >= obstacle.vertices.size()) {
          return absl::InvalidArgumentError(
              absl::StrCat("obstacle.triangle_indices[", i, "] = ", obstacle.triangle_indices[i],
                           " is out of range for ", obstacle.vertices.size(), " vertices"));
        }
      }
      for (size_t i = 0; i < obstacle.vertices.size(); ++i) {
        if (!(obstacle.vertices[i].cwiseAbs().maxCoeff() <= kMaxSize_m)) {  // false for NaN
          return absl::InvalidArgumentError(absl::StrCat("obstacle.vertices[", i,
                                                         "] must have finite coordinates within +-",
                                                         kMaxSize_m, " m"));
        }
      }
      return absl::OkStatus();
    }
  }
  return absl::InvalidArgumentError("obstacle.kind is not a known shape");
}

}  // namespace uavrecon::vehicle
