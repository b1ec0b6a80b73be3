// Issue 18: a mesh without texture coordinates gets a box projection by face normal. Its flat
// top, seen from above, must carry as many well-spread ORB corners as the texture gives a
// wall; the cylindrical projection used before streaked the top radially (v = z is constant
// there), leaving mostly edges. Before and after are both built here: "before" as an OBJ whose
// texture coordinates are the old cylindrical projection, "after" as the same OBJ without them.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "gtest/gtest.h"
#include "tests/sim/camera/orb_cells.h"
#include "sim/camera/renderer.h"
#include "sim/geometry/pose.h"
#include "sim/spec/defaults.h"
#include "sim/world/revolved_mesh.h"
#include "sim/world/scene.h"

namespace uavrecon::camera {
namespace {

constexpr double kTopZ_m = 2.0;

// A radius-1 m, 2 m tall revolved cylinder as OBJ; with `cylindrical_uvs`, with texture
// coordinates (u = angle x radius, v = z, in tiles of `tile_m`) as the loader made them before.
std::filesystem::path WriteCylinderObj(bool cylindrical_uvs, double tile_m) {
  auto mesh = world::RevolveProfile({{1.0, 0.0}, {1.0, kTopZ_m}}, 96);
  const auto path = std::filesystem::path(::testing::TempDir()) /
                    (cylindrical_uvs ? "top_cylindrical.obj" : "top_plain.obj");
  std::ofstream out(path);
  for (const auto& v : mesh->vertices) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  if (cylindrical_uvs) {
    for (const auto& v : mesh->vertices) {
      out << "vt " << std::atan2(v.y(), v.x()) * 1.0 / tile_m << " " << v.z() / tile_m << "\n";
    }
  }
  for (const auto& t : mesh->triangles) {
    out << "f";
    for (const uint32_t i : t) {
      out << " " << i + 1;
      if (cylindrical_uvs) out << "/" << i + 1;
    }
    out << "\n";
  }
  return path;
}

// ORB keypoints on the object, counted once per occupied 16x16-pixel cell, in a view straight
// down from 2 m above the top's centre (the top fills the view's middle; the walls are edge-on).
int WellSpreadTopKeypoints(bool cylindrical_uvs) {
  auto spec = spec::DefaultMissionSpec();
  const double tile_m = spec.scene().texture().tile_size_m();
  spec.mutable_scene()->mutable_object()->set_shape(uavrecon::v1::MESH);
  auto* mesh = spec.mutable_scene()->mutable_object()->mutable_mesh();
  mesh->set_path(WriteCylinderObj(cylindrical_uvs, tile_m).string());
  mesh->set_scale(1.0);
  auto scene = world::Scene::Create(spec.scene(), spec.seed());
  EXPECT_TRUE(scene.ok()) << scene.status();
  auto renderer = StereoRenderer::Create(spec.camera(), scene->get(), spec.seed());
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  T_world_body.translation() = Eigen::Vector3d(-0.1, 0.0, kTopZ_m + 2.0);  // camera over the axis
  T_world_body.linear() = geometry::BodyRotationFromYawPitch(0.0, M_PI / 2);
  return OccupiedObjectOrbCells(**renderer, T_world_body);
}

TEST(MeshTopTextureTest, BoxProjectionGivesTheTopCornersTheCylindricalOneStreaked) {
  const int before = WellSpreadTopKeypoints(true);
  const int after = WellSpreadTopKeypoints(false);
  RecordProperty("cells_cylindrical", before);
  RecordProperty("cells_box", after);
  std::cout << "occupied 16px cells with ORB keypoints on a mesh's top seen from above: cylindrical projection "
            << before << ", box projection " << after << "\n";
  EXPECT_GT(after, 100);
  EXPECT_GE(after, 2 * before);
}

}  // namespace
}  // namespace uavrecon::camera
