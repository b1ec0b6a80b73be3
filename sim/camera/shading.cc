#include "sim/camera/shading.h"

namespace uavrecon::camera::internal {

std::vector<TriangleShading> BuildTriangleShading(const world::TriangleMesh& mesh) {
  std::vector<TriangleShading> records(mesh.triangles.size());
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    TriangleShading& r = records[i];
    for (int k = 0; k < 3; ++k) {
      r.n0[k] = mesh.normals[t[0]][k];
      r.dn1[k] = mesh.normals[t[1]][k] - mesh.normals[t[0]][k];
      r.dn2[k] = mesh.normals[t[2]][k] - mesh.normals[t[0]][k];
    }
    for (int k = 0; k < 2; ++k) {
      r.uv0[k] = mesh.uvs_m[t[0]][k];
      r.duv1[k] = mesh.uvs_m[t[1]][k] - mesh.uvs_m[t[0]][k];
      r.duv2[k] = mesh.uvs_m[t[2]][k] - mesh.uvs_m[t[0]][k];
    }
  }
  return records;
}

}  // namespace uavrecon::camera::internal
