// The analytic objects of the spec (cylinder, cuboid, dome) as fine triangle meshes for ray
// casting, and their exact distance functions for ground truth.
//
// Every object stands on the ground (z = 0) with its axis on world z. The face resting on the
// ground is not part of the surface (it cannot be seen). Cylindrical mapping gives the wall
// surface coordinates (u = arc length, v = height); caps and box tops use (x, y).
#ifndef UAVRECON_SIM_WORLD_SHAPES_H_
#define UAVRECON_SIM_WORLD_SHAPES_H_

#include <Eigen/Core>

#include "sim/world/mesh.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::world {

// Segments around the axis of round shapes: a radius-1 m wall deviates from its true surface
// by at most r * (1 - cos(pi / 720)) = 9.5 um, far below the 1 mm the depth tests demand.
inline constexpr int kRoundSegments = 720;

// Round shapes stretch u slightly (less than half a tile over the circumference) so the wall
// holds a whole number of `tile_size_m` tiles and the texture has no seam.
// The radius whose circumference is the nearest whole number of `tile_size_m` tiles to that of
// `radius_m`: the u of a round wall is this radius times the angle about z.
double SeamlessRadius(double radius_m, double tile_size_m);
TriangleMesh CylinderMesh(const uavrecon::v1::CylinderSpec& cylinder, double tile_size_m);
TriangleMesh CuboidMesh(const uavrecon::v1::CuboidSpec& cuboid);
TriangleMesh DomeMesh(const uavrecon::v1::DomeSpec& dome, double tile_size_m);

// Exact Euclidean distance from `point_m` to the visible surface (wall and top, no bottom).
double CylinderDistance_m(const uavrecon::v1::CylinderSpec& cylinder, const Eigen::Vector3d& point_m);
double CuboidDistance_m(const uavrecon::v1::CuboidSpec& cuboid, const Eigen::Vector3d& point_m);
double DomeDistance_m(const uavrecon::v1::DomeSpec& dome, const Eigen::Vector3d& point_m);

}  // namespace uavrecon::world

#endif  // UAVRECON_SIM_WORLD_SHAPES_H_
