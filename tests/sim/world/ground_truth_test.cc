#include "sim/world/ground_truth.h"

#include <cmath>
#include <numbers>

#include "gtest/gtest.h"
#include "sim/world/shapes.h"

namespace uavrecon::world {
namespace {

uavrecon::v1::CylinderSpec ReferenceCylinder() {
  uavrecon::v1::CylinderSpec c;
  c.set_radius_m(1.0);
  c.set_height_m(4.5);
  return c;
}

TEST(GroundTruthTest, SampleCountMatchesDensityTimesArea) {
  const TriangleMesh mesh = CylinderMesh(ReferenceCylinder(), 1.0);
  const SurfaceSamples samples = SampleMeshSurface(mesh, 400.0, 7);
  const double expected = 400.0 * mesh.SurfaceArea_m2();
  EXPECT_NEAR(samples.points_m.size(), expected, 0.02 * expected);
  ASSERT_EQ(samples.normals.size(), samples.points_m.size());
}

TEST(GroundTruthTest, SamplesLieOnTheSurfaceWithOutwardNormals) {
  const auto cylinder = ReferenceCylinder();
  const SurfaceSamples samples = SampleMeshSurface(CylinderMesh(cylinder, 1.0), 100.0, 8);
  for (size_t i = 0; i < samples.points_m.size(); ++i) {
    const Eigen::Vector3d p = samples.points_m[i].cast<double>();
    ASSERT_LT(CylinderDistance_m(cylinder, p), 2e-5);
    const Eigen::Vector3d radial(p.x(), p.y(), 0);
    const Eigen::Vector3d n = samples.normals[i].cast<double>();
    EXPECT_GT(p.z() > 4.5 - 1e-6 ? n.z() : n.dot(radial.normalized()), 0.999);
  }
}

TEST(GroundTruthTest, SamplesAreUniformByArea) {
  const auto cylinder = ReferenceCylinder();
  const SurfaceSamples samples = SampleMeshSurface(CylinderMesh(cylinder, 1.0), 400.0, 9);
  int on_top = 0, lower_half = 0;
  for (const auto& p : samples.points_m) {
    if (p.z() > 4.5 - 1e-5) ++on_top;
    else if (p.z() < 2.25) ++lower_half;
  }
  const double total = samples.points_m.size();
  const double top_share = std::numbers::pi / (std::numbers::pi + 2 * std::numbers::pi * 4.5);
  EXPECT_NEAR(on_top / total, top_share, 0.01);
  EXPECT_NEAR(lower_half / (total - on_top), 0.5, 0.02);
}

TEST(GroundTruthTest, BottomFaceOfAMeshIsSkipped) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.normals = {{0, 0, -1}, {0, 0, -1}, {0, 0, -1}, {1, 0, 0}};
  mesh.uvs_m.assign(4, Eigen::Vector2f::Zero());
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}};  // the first faces down on the ground
  const SurfaceSamples samples = SampleMeshSurface(mesh, 1000.0, 1);
  for (const auto& p : samples.points_m) EXPECT_NEAR(p.y(), 0.0, 1e-6);
  EXPECT_NEAR(samples.points_m.size(), 500.0, 1.0);
}

TEST(GroundTruthTest, DeterministicForASeed) {
  const TriangleMesh mesh = CylinderMesh(ReferenceCylinder(), 1.0);
  const auto a = SampleMeshSurface(mesh, 50.0, 3), b = SampleMeshSurface(mesh, 50.0, 3);
  ASSERT_EQ(a.points_m.size(), b.points_m.size());
  for (size_t i = 0; i < a.points_m.size(); ++i) ASSERT_EQ(a.points_m[i], b.points_m[i]);
}

// Issue 22: sampling at the server's sample limit takes seconds, so it polls the cancel
// check as it goes; an unfired check changes nothing.
TEST(GroundTruthTest, ACancelCheckStopsSamplingAndAnUnfiredOneChangesNothing) {
  // One wall triangle of 0.5 m^2 at 1e5 samples per m^2: 50,000 samples in one triangle.
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  mesh.normals.assign(3, Eigen::Vector3f(0, -1, 0));
  mesh.uvs_m.assign(3, Eigen::Vector2f::Zero());
  mesh.triangles = {{0, 1, 2}};
  const SurfaceSamples full = SampleMeshSurface(mesh, 1e5, 5);
  ASSERT_NEAR(full.points_m.size(), 50000.0, 1.0);
  int polls = 0;
  const SurfaceSamples unfired = SampleMeshSurface(mesh, 1e5, 5, [&polls] {
    ++polls;
    return false;
  });
  EXPECT_EQ(unfired.points_m, full.points_m);
  EXPECT_EQ(polls, 1 + 50000 / 4096) << "before the triangle and every 4096 samples in it";
  int left = 2;
  const SurfaceSamples stopped = SampleMeshSurface(mesh, 1e5, 5, [&left] { return --left < 0; });
  ASSERT_EQ(stopped.points_m.size(), 8191u) << "stopped at the third poll, the second inside the triangle";
  for (size_t i = 0; i < stopped.points_m.size(); ++i) ASSERT_EQ(stopped.points_m[i], full.points_m[i]);
}

}  // namespace
}  // namespace uavrecon::world
