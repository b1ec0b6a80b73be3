#include "sim/world/mesh_loader.h"

#include <filesystem>
#include <fstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace uavrecon::world {
namespace {

using ::testing::HasSubstr;

// A unit cube from (-0.5,-0.5,-0.5) to (0.5,0.5,0.5) as an OBJ file (12 triangles).
std::filesystem::path WriteCubeObj(const std::string& name) {
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream f(path);
  f << "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 0.5 -0.5\n"
       "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n"
       "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
       "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
  return path;
}

uavrecon::v1::MeshSpec Placement(double scale, double yaw_deg, bool rest_on_ground) {
  uavrecon::v1::MeshSpec spec;
  spec.set_scale(scale);
  spec.set_yaw_deg(yaw_deg);
  spec.set_rest_on_ground(rest_on_ground);
  spec.mutable_position_m()->set_x(0.0);
  return spec;
}

TEST(MeshLoaderTest, ObjLoadsScaledAndResting) {
  auto mesh = LoadMeshFile(WriteCubeObj("cube.obj"), Placement(2.0, 0.0, true), 1.0);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->triangles.size(), 12u);
  EXPECT_NEAR(mesh->SurfaceArea_m2(), 6 * 4.0, 1e-5);
  float min_z = 1e9, max_z = -1e9;
  for (const auto& v : mesh->vertices) {
    min_z = std::min(min_z, v.z());
    max_z = std::max(max_z, v.z());
  }
  EXPECT_NEAR(min_z, 0.0, 1e-6);
  EXPECT_NEAR(max_z, 2.0, 1e-6);
}

TEST(MeshLoaderTest, InspectorMeasuresFootprintAfterYaw) {
  auto facts = InspectMeshFile(WriteCubeObj("cube2.obj"), Placement(2.0, 45.0, true));
  ASSERT_TRUE(facts.ok()) << facts.status();
  EXPECT_NEAR(facts->footprint_radius_m, std::sqrt(2.0), 1e-5);
  EXPECT_NEAR(facts->top_z_m, 2.0, 1e-5);
}

TEST(MeshLoaderTest, AsciiStlLoads) {
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "tri.stl";
  std::ofstream(path) << "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                         "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
  auto mesh = LoadMeshFile(path, Placement(1.0, 0.0, false), 1.0);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->triangles.size(), 1u);
  EXPECT_NEAR(mesh->SurfaceArea_m2(), 0.5, 1e-6);
}

TEST(MeshLoaderTest, MissingFileIsNotFound) {
  auto mesh = LoadMeshFile("/nonexistent/statue.obj", Placement(1.0, 0.0, true), 1.0);
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(mesh.status().message()), HasSubstr("/nonexistent/statue.obj"));
}

TEST(MeshLoaderTest, BrokenFileIsInvalidArgumentNamingIt) {
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "broken.ply";
  std::ofstream(path) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n";
  auto mesh = LoadMeshFile(path, Placement(1.0, 0.0, true), 1.0);
  ASSERT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(mesh.status().message()), HasSubstr("broken.ply"));
}

}  // namespace
}  // namespace uavrecon::world
