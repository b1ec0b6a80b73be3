#include "sim/world/shapes.h"

#include <cmath>
#include <numbers>
#include <random>

#include "gtest/gtest.h"

namespace uavrecon::world {
namespace {

constexpr double kPi = std::numbers::pi;

uavrecon::v1::CylinderSpec Cylinder(double r, double h) {
  uavrecon::v1::CylinderSpec c;
  c.set_radius_m(r);
  c.set_height_m(h);
  return c;
}

TEST(ShapesTest, CylinderMeshAreaIsWallPlusTop) {
  const TriangleMesh mesh = CylinderMesh(Cylinder(1.0, 4.5), 1.0);
  // A 720-gon has area (n/2) sin(2 pi / n) r^2 and perimeter 2 n sin(pi / n) r.
  const double n = kRoundSegments;
  const double expected = 2 * n * std::sin(kPi / n) * 4.5 + 0.5 * n * std::sin(2 * kPi / n);
  EXPECT_NEAR(mesh.SurfaceArea_m2(), expected, 1e-6 * expected);
  EXPECT_NEAR(mesh.SurfaceArea_m2(), 2 * kPi * 4.5 + kPi, 2e-4 * (2 * kPi * 4.5 + kPi));
}

TEST(ShapesTest, DomeMeshAreaIsWallPlusHemisphere) {
  uavrecon::v1::DomeSpec dome;
  dome.set_radius_m(1.0);
  dome.set_wall_height_m(3.5);
  const double expected = 2 * kPi * 3.5 + 2 * kPi;
  EXPECT_NEAR(DomeMesh(dome, 1.0).SurfaceArea_m2(), expected, 1e-3 * expected);
}

TEST(ShapesTest, CuboidMeshAreaIsFourSidesPlusTop) {
  uavrecon::v1::CuboidSpec box;
  box.set_size_x_m(2.0);
  box.set_size_y_m(1.0);
  box.set_height_m(3.0);
  box.set_yaw_deg(30.0);
  EXPECT_NEAR(CuboidMesh(box).SurfaceArea_m2(), 2 * (2 + 1) * 3 + 2, 1e-5);  // float vertices
}

TEST(ShapesTest, MeshVerticesLieOnTheAnalyticSurface) {
  const auto cylinder = Cylinder(1.3, 2.0);
  for (const auto& v : CylinderMesh(cylinder, 1.0).vertices)
    EXPECT_LT(CylinderDistance_m(cylinder, v.cast<double>()), 1e-6);
  uavrecon::v1::DomeSpec dome;
  dome.set_radius_m(0.8);
  dome.set_wall_height_m(1.0);
  for (const auto& v : DomeMesh(dome, 1.0).vertices) EXPECT_LT(DomeDistance_m(dome, v.cast<double>()), 1e-6);
  uavrecon::v1::CuboidSpec box;
  box.set_size_x_m(2.0);
  box.set_size_y_m(1.0);
  box.set_height_m(3.0);
  box.set_yaw_deg(-20.0);
  for (const auto& v : CuboidMesh(box).vertices) EXPECT_LT(CuboidDistance_m(box, v.cast<double>()), 1e-6);
}

TEST(ShapesTest, CylinderDistanceKnownPoints) {
  const auto c = Cylinder(1.0, 4.5);
  EXPECT_NEAR(CylinderDistance_m(c, {4, 0, 2}), 3.0, 1e-12);              // beside the wall
  EXPECT_NEAR(CylinderDistance_m(c, {0, 0, 5.5}), 1.0, 1e-12);            // above the top
  EXPECT_NEAR(CylinderDistance_m(c, {0.5, 0, 2}), 0.5, 1e-12);            // inside, nearest wall
  EXPECT_NEAR(CylinderDistance_m(c, {2, 0, 5.5}), std::sqrt(2.0), 1e-12); // diagonal to the rim
  EXPECT_NEAR(CylinderDistance_m(c, {0, 0, 0}), 1.0, 1e-12);              // bottom is not surface
}

TEST(ShapesTest, CuboidDistanceKnownPoints) {
  uavrecon::v1::CuboidSpec box;
  box.set_size_x_m(2.0);
  box.set_size_y_m(2.0);
  box.set_height_m(4.0);
  box.set_yaw_deg(45.0);
  const double s = std::sqrt(0.5);
  // Along the rotated +x face normal.
  EXPECT_NEAR(CuboidDistance_m(box, {3 * s, 3 * s, 2}), 2.0, 1e-9);
  EXPECT_NEAR(CuboidDistance_m(box, {0, 0, 6}), 2.0, 1e-9);
  // Outside a vertical edge: the edge of the rotated box at (0, sqrt 2).
  EXPECT_NEAR(CuboidDistance_m(box, {0, std::sqrt(2.0) + 1.0, 2}), 1.0, 1e-9);
}

TEST(ShapesTest, DomeDistanceKnownPoints) {
  uavrecon::v1::DomeSpec dome;
  dome.set_radius_m(1.0);
  dome.set_wall_height_m(3.5);
  EXPECT_NEAR(DomeDistance_m(dome, {0, 0, 6.5}), 2.0, 1e-12);     // above the pole (4.5 m)
  EXPECT_NEAR(DomeDistance_m(dome, {3, 0, 2}), 2.0, 1e-12);       // beside the wall
  EXPECT_NEAR(DomeDistance_m(dome, {2, 0, 4.5}), std::sqrt(5.0) - 1.0, 1e-12);
}

TEST(ShapesTest, SurfaceCoordinatesWrapWithoutSeam) {
  const TriangleMesh mesh = CylinderMesh(Cylinder(1.0, 1.0), 1.0);
  // The seam column sits at u = 0 and u = 6 tiles exactly (circumference rounded to 6 tiles).
  float max_u = 0;
  for (const auto& uv : mesh.uvs_m) max_u = std::max(max_u, uv.x());
  EXPECT_NEAR(max_u, 6.0, 1e-5);
}

}  // namespace
}  // namespace uavrecon::world
