#include "sim/world/shapes.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "sim/geometry/angles.h"

namespace uavrecon::world {
namespace {

constexpr double kPi = std::numbers::pi;

uint32_t AddVertex(TriangleMesh& mesh, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                   const Eigen::Vector2d& uv) {
  mesh.vertices.push_back(p.cast<float>());
  mesh.normals.push_back(n.normalized().cast<float>());
  mesh.uvs_m.push_back(uv.cast<float>());
  return static_cast<uint32_t>(mesh.vertices.size() - 1);
}

// A surface of revolution about z from a profile of (radius, z, normal_r, normal_z, v) rings.
struct Ring {
  double radius_m, z_m, normal_r, normal_z, v_m;
};

void AddRevolution(TriangleMesh& mesh, const std::vector<Ring>& rings, double u_radius_m) {
  const uint32_t first = static_cast<uint32_t>(mesh.vertices.size());
  const int columns = kRoundSegments + 1;  // the seam column is duplicated for the texture
  for (const Ring& ring : rings) {
    for (int i = 0; i < columns; ++i) {
      const double theta = 2 * kPi * i / kRoundSegments;
      const double c = std::cos(theta), s = std::sin(theta);
      AddVertex(mesh, {ring.radius_m * c, ring.radius_m * s, ring.z_m},
                {ring.normal_r * c, ring.normal_r * s, ring.normal_z}, {u_radius_m * theta, ring.v_m});
    }
  }
  for (size_t r = 0; r + 1 < rings.size(); ++r) {
    for (int i = 0; i < kRoundSegments; ++i) {
      const uint32_t a = first + r * columns + i, b = a + 1;
      const uint32_t c = a + columns, d = b + columns;
      // Skip the triangle of each quad that collapses at a pole (radius 0).
      if (rings[r].radius_m > 0) mesh.triangles.push_back({a, b, d});
      if (rings[r + 1].radius_m > 0) mesh.triangles.push_back({a, d, c});
    }
  }
}

void AddDisk(TriangleMesh& mesh, double radius_m, double z_m) {
  const uint32_t centre = AddVertex(mesh, {0, 0, z_m}, {0, 0, 1}, {0, 0});
  const uint32_t first = static_cast<uint32_t>(mesh.vertices.size());
  for (int i = 0; i < kRoundSegments; ++i) {
    const double theta = 2 * kPi * i / kRoundSegments;
    const Eigen::Vector3d p(radius_m * std::cos(theta), radius_m * std::sin(theta), z_m);
    AddVertex(mesh, p, {0, 0, 1}, {p.x(), p.y()});
  }
  for (int i = 0; i < kRoundSegments; ++i) {
    mesh.triangles.push_back({centre, first + i, first + (i + 1) % kRoundSegments});
  }
}

void AddQuad(TriangleMesh& mesh, const Eigen::Vector3d& origin, const Eigen::Vector3d& edge_u,
             const Eigen::Vector3d& edge_v, const Eigen::Vector2d& uv_origin_m) {
  const Eigen::Vector3d n = edge_u.cross(edge_v).normalized();
  const double lu = edge_u.norm(), lv = edge_v.norm();
  const uint32_t a = AddVertex(mesh, origin, n, uv_origin_m);
  const uint32_t b = AddVertex(mesh, origin + edge_u, n, uv_origin_m + Eigen::Vector2d(lu, 0));
  const uint32_t c = AddVertex(mesh, origin + edge_u + edge_v, n, uv_origin_m + Eigen::Vector2d(lu, lv));
  const uint32_t d = AddVertex(mesh, origin + edge_v, n, uv_origin_m + Eigen::Vector2d(0, lv));
  mesh.triangles.push_back({a, b, c});
  mesh.triangles.push_back({a, c, d});
}


// Distance from p to the disk of radius r at height z (normal along z).
double DiskDistance(double rho, double dz, double r) {
  return rho <= r ? std::abs(dz) : std::hypot(rho - r, dz);
}

// Distance from p to the lateral wall of radius r between heights z0 and z1.
double WallDistance(double rho, double z, double r, double z0, double z1) {
  const double dz = z < z0 ? z0 - z : (z > z1 ? z - z1 : 0.0);
  return std::hypot(rho - r, dz);
}

// Distance from p (in the rectangle's frame) to the rectangle [0,a]x[0,b] in its plane.
double RectangleDistance(double x, double y, double normal_offset, double a, double b) {
  const double dx = x < 0 ? -x : (x > a ? x - a : 0.0);
  const double dy = y < 0 ? -y : (y > b ? y - b : 0.0);
  return std::sqrt(dx * dx + dy * dy + normal_offset * normal_offset);
}

}  // namespace

double SeamlessRadius(double radius_m, double tile_size_m) {
  const double tiles = std::max(1.0, std::round(2 * kPi * radius_m / tile_size_m));
  return tiles * tile_size_m / (2 * kPi);
}

double TriangleMesh::TriangleArea_m2(size_t index) const {
  const auto& t = triangles[index];
  const Eigen::Vector3d a = vertices[t[0]].cast<double>(), b = vertices[t[1]].cast<double>(),
                        c = vertices[t[2]].cast<double>();
  return 0.5 * (b - a).cross(c - a).norm();
}

double TriangleMesh::SurfaceArea_m2() const {
  double area = 0;
  for (size_t i = 0; i < triangles.size(); ++i) area += TriangleArea_m2(i);
  return area;
}

TriangleMesh CylinderMesh(const uavrecon::v1::CylinderSpec& cylinder, double tile_size_m) {
  TriangleMesh mesh;
  const double r = cylinder.radius_m(), h = cylinder.height_m();
  AddRevolution(mesh, {{r, 0, 1, 0, 0}, {r, h, 1, 0, h}}, SeamlessRadius(r, tile_size_m));
  AddDisk(mesh, r, h);
  return mesh;
}

TriangleMesh CuboidMesh(const uavrecon::v1::CuboidSpec& cuboid) {
  TriangleMesh mesh;
  const double hx = cuboid.size_x_m() / 2, hy = cuboid.size_y_m() / 2, h = cuboid.height_m();
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(geometry::DegToRad(cuboid.yaw_deg()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // Corners counter-clockwise seen from above; each side's outward normal is edge x up.
  const Eigen::Vector3d corners[4] = {r * Eigen::Vector3d(hx, -hy, 0), r * Eigen::Vector3d(hx, hy, 0),
                                      r * Eigen::Vector3d(-hx, hy, 0), r * Eigen::Vector3d(-hx, -hy, 0)};
  const Eigen::Vector3d up(0, 0, h);
  double u_m = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d edge = corners[(i + 1) % 4] - corners[i];
    AddQuad(mesh, corners[i], edge, up, {u_m, 0});
    u_m += edge.norm();
  }
  const Eigen::Vector3d top = corners[3] + up;
  AddQuad(mesh, top, corners[0] - corners[3], corners[2] - corners[3], {top.x(), top.y()});
  // Use (x, y) for the top's texture coordinates, like the round caps.
  for (size_t v = mesh.vertices.size() - 4; v < mesh.vertices.size(); ++v) {
    mesh.uvs_m[v] = mesh.vertices[v].head<2>();
  }
  return mesh;
}

TriangleMesh DomeMesh(const uavrecon::v1::DomeSpec& dome, double tile_size_m) {
  TriangleMesh mesh;
  const double r = dome.radius_m(), hw = dome.wall_height_m();
  std::vector<Ring> rings;
  if (hw > 0) rings.push_back({r, 0, 1, 0, 0});
  constexpr int kLatitudes = 180;
  for (int j = 0; j <= kLatitudes; ++j) {
    const double phi = (kPi / 2) * j / kLatitudes;  // 0 at the rim, pi/2 at the pole
    rings.push_back({j == kLatitudes ? 0.0 : r * std::cos(phi), hw + r * std::sin(phi), std::cos(phi),
                     std::sin(phi), hw + r * phi});
  }
  AddRevolution(mesh, rings, SeamlessRadius(r, tile_size_m));
  return mesh;
}

double CylinderDistance_m(const uavrecon::v1::CylinderSpec& cylinder, const Eigen::Vector3d& p) {
  const double rho = std::hypot(p.x(), p.y());
  const double r = cylinder.radius_m(), h = cylinder.height_m();
  return std::min(WallDistance(rho, p.z(), r, 0, h), DiskDistance(rho, p.z() - h, r));
}

double CuboidDistance_m(const uavrecon::v1::CuboidSpec& cuboid, const Eigen::Vector3d& p_world) {
  const double yaw = geometry::DegToRad(cuboid.yaw_deg());
  // Into the box frame (centre of the footprint at the origin).
  const double c = std::cos(-yaw), s = std::sin(-yaw);
  const double x = c * p_world.x() - s * p_world.y(), y = s * p_world.x() + c * p_world.y();
  const double z = p_world.z();
  const double a = cuboid.size_x_m(), b = cuboid.size_y_m(), h = cuboid.height_m();
  const double hx = a / 2, hy = b / 2;
  double d = RectangleDistance(x + hx, y + hy, z - h, a, b);           // top
  d = std::min(d, RectangleDistance(y + hy, z, x - hx, b, h));         // +x face
  d = std::min(d, RectangleDistance(y + hy, z, x + hx, b, h));         // -x face
  d = std::min(d, RectangleDistance(x + hx, z, y - hy, a, h));         // +y face
  d = std::min(d, RectangleDistance(x + hx, z, y + hy, a, h));         // -y face
  return d;
}

double DomeDistance_m(const uavrecon::v1::DomeSpec& dome, const Eigen::Vector3d& p) {
  const double rho = std::hypot(p.x(), p.y());
  const double r = dome.radius_m(), hw = dome.wall_height_m();
  const double dz = p.z() - hw;
  // Hemisphere above the rim: radial distance to the sphere when above its equator, else the
  // nearest point is on the rim circle.
  const double cap = dz >= 0 ? std::abs(std::hypot(rho, dz) - r) : std::hypot(rho - r, dz);
  if (hw <= 0) return cap;
  return std::min(cap, WallDistance(rho, p.z(), r, 0, hw));
}

}  // namespace uavrecon::world
