#include "sim/world/revolved_mesh.h"

#include <cmath>
#include <fstream>
#include <numbers>

#include "absl/strings/str_format.h"

namespace uavrecon::world {
namespace {

absl::Status CheckProfile(const std::vector<ProfilePoint>& profile, int segments) {
  if (profile.size() < 2) {
    return absl::InvalidArgumentError(absl::StrFormat("a profile needs at least 2 points, got %d", profile.size()));
  }
  if (segments < 3) return absl::InvalidArgumentError(absl::StrFormat("segments must be >= 3, got %d", segments));
  for (size_t i = 0; i < profile.size(); ++i) {
    const ProfilePoint& p = profile[i];
    if (!(std::isfinite(p.radius_m) && p.radius_m >= 0.0 && std::isfinite(p.z_m))) {
      return absl::InvalidArgumentError(
          absl::StrFormat("profile point %d: radius must be finite and >= 0 and z finite, got (%g, %g)", i,
                          p.radius_m, p.z_m));
    }
    if (i > 0 && !(p.z_m > profile[i - 1].z_m)) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "profile point %d: heights must increase, got z %g after %g", i, p.z_m, profile[i - 1].z_m));
    }
  }
  return absl::OkStatus();
}

// Appends a fan closing ring `ring` (its `segments` vertices from index `first`) at its centre.
void CloseRing(TriangleMesh& mesh, uint32_t first, int segments, double z_m, bool facing_up) {
  const uint32_t centre = static_cast<uint32_t>(mesh.vertices.size());
  mesh.vertices.push_back(Eigen::Vector3f(0.0f, 0.0f, static_cast<float>(z_m)));
  for (int s = 0; s < segments; ++s) {
    const uint32_t a = first + s, b = first + (s + 1) % segments;
    if (facing_up) {
      mesh.triangles.push_back({centre, a, b});
    } else {
      mesh.triangles.push_back({centre, b, a});
    }
  }
}

}  // namespace

absl::StatusOr<TriangleMesh> RevolveProfile(const std::vector<ProfilePoint>& profile, int segments) {
  if (absl::Status status = CheckProfile(profile, segments); !status.ok()) return status;
  TriangleMesh mesh;
  for (const ProfilePoint& p : profile) {
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * std::numbers::pi * s / segments;
      mesh.vertices.push_back(Eigen::Vector3f(static_cast<float>(p.radius_m * std::cos(a)),
                                              static_cast<float>(p.radius_m * std::sin(a)),
                                              static_cast<float>(p.z_m)));
    }
  }
  // Side bands, counter-clockwise seen from outside (normal out of the solid).
  for (size_t i = 0; i + 1 < profile.size(); ++i) {
    const uint32_t low = static_cast<uint32_t>(i * segments), high = low + segments;
    for (int s = 0; s < segments; ++s) {
      const uint32_t next = (s + 1) % segments;
      mesh.triangles.push_back({low + s, low + next, high + next});
      mesh.triangles.push_back({low + s, high + next, high + s});
    }
  }
  if (profile.front().radius_m > 0) CloseRing(mesh, 0, segments, profile.front().z_m, false);
  if (profile.back().radius_m > 0) {
    CloseRing(mesh, static_cast<uint32_t>((profile.size() - 1) * segments), segments, profile.back().z_m, true);
  }
  // Face normals averaged per vertex, as a loader's smooth normals would be.
  mesh.normals.assign(mesh.vertices.size(), Eigen::Vector3f::Zero());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3f n =
        (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    for (const uint32_t v : t) mesh.normals[v] += n;
  }
  for (auto& n : mesh.normals) n = n.norm() > 0 ? n.normalized() : Eigen::Vector3f(0, 0, 1);
  mesh.uvs_m.assign(mesh.vertices.size(), Eigen::Vector2f::Zero());
  return mesh;
}

std::vector<ProfilePoint> OverhangNarrowTopProfile() {
  return {{0.6, 0.0}, {0.6, 1.2}, {1.1, 1.6}, {1.0, 2.0}, {0.6, 2.5}, {0.3, 3.0}, {0.1, 3.4}};
}

absl::Status WriteObjFile(const TriangleMesh& mesh, const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) return absl::InternalError(absl::StrFormat("cannot write %s", path.string()));
  out << "# uavrecon revolved profile: vertices and faces only (no normals, no texture coordinates)\n";
  for (const auto& v : mesh.vertices) out << absl::StrFormat("v %.6f %.6f %.6f\n", v.x(), v.y(), v.z());
  for (const auto& t : mesh.triangles) out << absl::StrFormat("f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
  out.close();
  if (!out) return absl::InternalError(absl::StrFormat("writing %s failed", path.string()));
  return absl::OkStatus();
}

}  // namespace uavrecon::world
