// Triangle meshes with per-vertex normals and surface coordinates in metres.
#ifndef UAVRECON_SIM_WORLD_MESH_H_
#define UAVRECON_SIM_WORLD_MESH_H_

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace uavrecon::world {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;  // world frame, metres
  std::vector<Eigen::Vector3f> normals;   // unit, per vertex, pointing out of the object
  std::vector<Eigen::Vector2f> uvs_m;     // surface coordinates in metres (texture space)
  std::vector<std::array<uint32_t, 3>> triangles;

  // Sum of triangle areas (m^2).
  double SurfaceArea_m2() const;
  // Area of triangle `index` (m^2).
  double TriangleArea_m2(size_t index) const;
};

}  // namespace uavrecon::world

#endif  // UAVRECON_SIM_WORLD_MESH_H_
