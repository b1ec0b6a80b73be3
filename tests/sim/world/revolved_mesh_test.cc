#include "sim/world/revolved_mesh.h"

#include <cmath>
#include <filesystem>
#include <numbers>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/world/mesh_loader.h"

namespace uavrecon::world {
namespace {

using ::testing::HasSubstr;

uavrecon::v1::MeshSpec AsIs() {
  uavrecon::v1::MeshSpec spec;
  spec.set_scale(1.0);
  return spec;
}

TEST(RevolvedMeshTest, ACylinderProfileGivesAClosedCylinderWithOutwardNormals) {
  auto mesh = RevolveProfile({{1.0, 0.0}, {1.0, 2.0}}, 256);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  // Wall 2 pi r h plus two discs, less the polygon's chord loss (under 0.01% at 256 steps).
  EXPECT_NEAR(mesh->SurfaceArea_m2(), 2 * std::numbers::pi * 2.0 + 2 * std::numbers::pi, 0.01);
  for (const auto& t : mesh->triangles) {
    const Eigen::Vector3f a = mesh->vertices[t[0]], b = mesh->vertices[t[1]], c = mesh->vertices[t[2]];
    const Eigen::Vector3f normal = (b - a).cross(c - a);
    const Eigen::Vector3f centre = (a + b + c) / 3.0f;
    // Out of the solid: away from the axis on the wall, up on the top, down on the bottom.
    const Eigen::Vector3f out = centre.z() > 1.999f   ? Eigen::Vector3f::UnitZ()
                                : centre.z() < 0.001f ? -Eigen::Vector3f::UnitZ()
                                                      : Eigen::Vector3f(centre.x(), centre.y(), 0.0f);
    EXPECT_GT(normal.dot(out), 0.0f);
  }
}

TEST(RevolvedMeshTest, BadProfilesAreRefusedNamingThePoint) {
  EXPECT_THAT(RevolveProfile({{1.0, 0.0}}, 16).status().message(), HasSubstr("at least 2 points"));
  EXPECT_THAT(RevolveProfile({{1.0, 0.0}, {1.0, 0.0}}, 16).status().message(),
              HasSubstr("profile point 1: heights must increase"));
  EXPECT_THAT(RevolveProfile({{1.0, 0.0}, {-1.0, 1.0}}, 16).status().message(), HasSubstr("profile point 1"));
  EXPECT_THAT(RevolveProfile({{1.0, 0.0}, {1.0, NAN}}, 16).status().message(), HasSubstr("profile point 1"));
  EXPECT_THAT(RevolveProfile({{1.0, 0.0}, {1.0, 1.0}}, 2).status().message(), HasSubstr("segments"));
}

TEST(RevolvedMeshTest, TheTestObjectRoundTripsThroughAnObjWithoutUvs) {
  auto mesh = RevolveProfile(OverhangNarrowTopProfile(), 96);
  ASSERT_TRUE(mesh.ok());
  const auto path = std::filesystem::path(::testing::TempDir()) / "overhang.obj";
  ASSERT_TRUE(WriteObjFile(*mesh, path).ok());
  auto loaded = LoadMeshFile(path, AsIs(), 1.0);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->triangles.size(), mesh->triangles.size());
  EXPECT_NEAR(loaded->SurfaceArea_m2(), mesh->SurfaceArea_m2(), 1e-3);
  auto facts = InspectMeshFile(path, AsIs());
  ASSERT_TRUE(facts.ok());
  EXPECT_NEAR(facts->top_z_m, 3.4, 1e-5);
  EXPECT_NEAR(facts->footprint_radius_m, 1.1, 1e-5);  // the overhang is the widest part
}

// Issue 18: a mesh without UVs is textured by a box projection by face normal, so its flat
// top gets the texture's own (x, y) metres, not radial streaks of a cylindrical projection.
TEST(RevolvedMeshTest, MeshesWithoutUvsGetABoxProjectionByFaceNormal) {
  auto mesh = RevolveProfile({{1.0, 0.0}, {1.0, 2.0}}, 64);
  ASSERT_TRUE(mesh.ok());
  const auto path = std::filesystem::path(::testing::TempDir()) / "cylinder.obj";
  ASSERT_TRUE(WriteObjFile(*mesh, path).ok());
  auto loaded = LoadMeshFile(path, AsIs(), 1.0);
  ASSERT_TRUE(loaded.ok());
  // The seams between walls facing x and walls facing y, and the rim, split vertices.
  EXPECT_GT(loaded->vertices.size(), mesh->vertices.size());
  int top = 0, wall = 0;
  for (const auto& t : loaded->triangles) {
    const Eigen::Vector3f a = loaded->vertices[t[0]], b = loaded->vertices[t[1]], c = loaded->vertices[t[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
    for (const uint32_t v : t) {
      const Eigen::Vector3f& p = loaded->vertices[v];
      const Eigen::Vector2f& uv = loaded->uvs_m[v];
      if (std::abs(n.z()) > 0.9f) {
        EXPECT_EQ(uv, Eigen::Vector2f(p.x(), p.y()));  // tops and bottoms: (x, y)
        ++top;
      } else if (std::abs(n.x()) > std::abs(n.y())) {
        EXPECT_EQ(uv, Eigen::Vector2f(p.y(), p.z()));  // walls facing x: (y, z)
        ++wall;
      } else {
        EXPECT_EQ(uv, Eigen::Vector2f(p.x(), p.z()));  // walls facing y: (x, z)
        ++wall;
      }
    }
  }
  EXPECT_GT(top, 0);
  EXPECT_GT(wall, 0);
}

}  // namespace
}  // namespace uavrecon::world
