#include "sim/world/mesh_loader.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "absl/strings/str_cat.h"
#include "sim/geometry/angles.h"

namespace uavrecon::world {
namespace {

// Box (triplanar) projection for meshes without texture coordinates (issue 18): each
// triangle takes the two world coordinates across the axis its face normal is nearest to, so
// walls, tops and bottoms all get the texture at its own scale (metres). A cylindrical
// projection about z, used before, stretched every horizontal surface into radial streaks.
// Vertices shared by faces that project along different axes are split, one copy per axis
// (positions and normals unchanged), so each face's coordinates are its own.
void ProjectTexturePerFace(TriangleMesh& mesh) {
  std::map<std::pair<uint32_t, int>, uint32_t> copies;
  const size_t original_vertices = mesh.vertices.size();
  std::vector<bool> used(original_vertices, false);
  std::vector<int> axis_of(original_vertices, -1);
  for (auto& triangle : mesh.triangles) {
    const Eigen::Vector3f& a = mesh.vertices[triangle[0]];
    const Eigen::Vector3f normal = (mesh.vertices[triangle[1]] - a).cross(mesh.vertices[triangle[2]] - a);
    int axis = 2;
    if (std::abs(normal.x()) > std::abs(normal.y()) && std::abs(normal.x()) > std::abs(normal.z())) {
      axis = 0;
    } else if (std::abs(normal.y()) > std::abs(normal.z())) {
      axis = 1;
    }
    for (uint32_t& index : triangle) {
      if (!used[index]) {
        used[index] = true;
        axis_of[index] = axis;
        continue;
      }
      if (axis_of[index] == axis) continue;
      auto [it, inserted] = copies.try_emplace({index, axis}, static_cast<uint32_t>(mesh.vertices.size()));
      if (inserted) {
        mesh.vertices.push_back(mesh.vertices[index]);
        mesh.normals.push_back(mesh.normals[index]);
        mesh.uvs_m.push_back(Eigen::Vector2f::Zero());
        axis_of.push_back(axis);
        used.push_back(true);
      }
      index = it->second;
    }
  }
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f& v = mesh.vertices[i];
    switch (axis_of[i]) {
      case 0: mesh.uvs_m[i] = Eigen::Vector2f(v.y(), v.z()); break;
      case 1: mesh.uvs_m[i] = Eigen::Vector2f(v.x(), v.z()); break;
      default: mesh.uvs_m[i] = Eigen::Vector2f(v.x(), v.y()); break;
    }
  }
}

}  // namespace

absl::StatusOr<TriangleMesh> LoadMeshFile(const std::filesystem::path& path,
                                          const uavrecon::v1::MeshSpec& spec, double tile_size_m) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    return absl::NotFoundError(absl::StrCat("mesh file not found: ", path.string()));
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_GenSmoothNormals | aiProcess_PreTransformVertices |
                         aiProcess_SortByPType | aiProcess_FindInvalidData);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("mesh file ", path.string(), " does not parse: ", importer.GetErrorString()));
  }

  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(geometry::DegToRad(spec.yaw_deg()), Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(geometry::DegToRad(spec.pitch_deg()), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(geometry::DegToRad(spec.roll_deg()), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Vector3d translation(spec.position_m().x(), spec.position_m().y(),
                                    spec.position_m().z());

  TriangleMesh mesh;
  bool has_uvs = true;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    if (!(part->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const uint32_t base = static_cast<uint32_t>(mesh.vertices.size());
    has_uvs = has_uvs && part->HasTextureCoords(0);
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      const Eigen::Vector3d placed =
          rotation * (spec.scale() * Eigen::Vector3d(p.x, p.y, p.z)) + translation;
      mesh.vertices.push_back(placed.cast<float>());
      Eigen::Vector3d n(0, 0, 1);
      if (part->HasNormals()) {
        const aiVector3D& q = part->mNormals[v];
        n = rotation * Eigen::Vector3d(q.x, q.y, q.z);
        if (!(n.norm() > 0)) n = Eigen::Vector3d(0, 0, 1);
      }
      mesh.normals.push_back(n.normalized().cast<float>());
      if (part->HasTextureCoords(0)) {
        const aiVector3D& t = part->mTextureCoords[0][v];
        mesh.uvs_m.push_back(Eigen::Vector2f(t.x, t.y) * static_cast<float>(tile_size_m));
      } else {
        mesh.uvs_m.push_back(Eigen::Vector2f::Zero());
      }
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  if (mesh.triangles.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("mesh file ", path.string(), " holds no triangles"));
  }
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) {
      return absl::InvalidArgumentError(
          absl::StrCat("mesh file ", path.string(), " has a vertex that is not a finite number"));
    }
  }

  if (spec.rest_on_ground()) {
    float min_z = std::numeric_limits<float>::infinity();
    for (const auto& v : mesh.vertices) min_z = std::min(min_z, v.z());
    for (auto& v : mesh.vertices) v.z() -= min_z;
  }
  if (!has_uvs) ProjectTexturePerFace(mesh);
  return mesh;
}

absl::StatusOr<spec::MeshFacts> InspectMeshFile(const std::filesystem::path& path,
                                                const uavrecon::v1::MeshSpec& mesh_spec) {
  auto mesh = LoadMeshFile(path, mesh_spec, 1.0);
  if (!mesh.ok()) return mesh.status();
  spec::MeshFacts facts;
  facts.top_z_m = -std::numeric_limits<double>::infinity();
  for (const auto& v : mesh->vertices) {
    facts.footprint_radius_m = std::max(facts.footprint_radius_m, std::hypot<double>(v.x(), v.y()));
    facts.top_z_m = std::max(facts.top_z_m, static_cast<double>(v.z()));
  }
  facts.surface_area_m2 = mesh->SurfaceArea_m2();
  return facts;
}

}  // namespace uavrecon::world
