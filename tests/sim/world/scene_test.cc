#include "sim/world/scene.h"

#include <filesystem>
#include <fstream>
#include <random>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/spec/defaults.h"
#include "sim/world/shapes.h"

namespace uavrecon::world {
namespace {

using ::testing::HasSubstr;

TEST(SceneTest, ReferenceSceneHasTheCylinderAndGround) {
  auto scene = Scene::Create(spec::DefaultMissionSpec().scene(), 1);
  ASSERT_TRUE(scene.ok()) << scene.status();
  EXPECT_NEAR((*scene)->object_footprint_radius_m(), 1.0, 1e-6);
  EXPECT_NEAR((*scene)->object_bounds().max().z(), 4.5, 1e-6);
  EXPECT_TRUE((*scene)->has_ground());
  ASSERT_NE((*scene)->ground_texture(), nullptr);
  EXPECT_NEAR((*scene)->light_direction().norm(), 1.0, 1e-12);
  EXPECT_NEAR((*scene)->DistanceToSurface_m({4, 0, 2}), 3.0, 1e-12);
}

// The Embree point query used for meshes agrees with the analytic distance on the same shape.
TEST(SceneTest, MeshDistanceMatchesAnalyticDistance) {
  // Write the default cylinder's own tessellation as an OBJ and load it as a mesh object.
  uavrecon::v1::SceneSpec spec = spec::DefaultMissionSpec().scene();
  const TriangleMesh cylinder = CylinderMesh(spec.object().cylinder(), 1.0);
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "cyl.obj";
  {
    std::ofstream f(path);
    for (const auto& v : cylinder.vertices) f << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
    for (const auto& t : cylinder.triangles) f << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  }
  auto analytic = Scene::Create(spec, 1);
  spec.mutable_object()->set_shape(uavrecon::v1::MESH);
  spec.mutable_object()->mutable_mesh()->set_path(path.string());
  spec.mutable_object()->mutable_mesh()->set_scale(1.0);
  spec.mutable_object()->mutable_mesh()->set_rest_on_ground(false);
  auto mesh = Scene::Create(spec, 1);
  ASSERT_TRUE(analytic.ok() && mesh.ok()) << mesh.status();
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> xy(-4, 4), z(-1, 7);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p(xy(rng), xy(rng), z(rng));
    // The tessellation and OBJ's printed precision differ from the true cylinder by < 0.1 mm.
    EXPECT_NEAR((*mesh)->DistanceToSurface_m(p), (*analytic)->DistanceToSurface_m(p), 1e-4) << p.transpose();
  }
}

TEST(SceneTest, MissingMeshFileIsAClearError) {
  uavrecon::v1::SceneSpec spec = spec::DefaultMissionSpec().scene();
  spec.mutable_object()->set_shape(uavrecon::v1::MESH);
  spec.mutable_object()->mutable_mesh()->set_path("no/such/mesh.stl");
  auto scene = Scene::Create(spec, 1);
  EXPECT_EQ(scene.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(scene.status().message()), HasSubstr("no/such/mesh.stl"));
}

TEST(SceneTest, GroundCanBeDisabled) {
  uavrecon::v1::SceneSpec spec = spec::DefaultMissionSpec().scene();
  spec.mutable_ground()->set_enabled(false);
  auto scene = Scene::Create(spec, 1);
  ASSERT_TRUE(scene.ok());
  EXPECT_EQ((*scene)->ground_texture(), nullptr);
}

}  // namespace
}  // namespace uavrecon::world
