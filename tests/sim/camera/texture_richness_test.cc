// Texture richness as SLAM sees it (thesis 5.1.1): on a view of the cylinder at 3 m, ORB with
// 1000 features finds at least 4x more well-spread keypoints on scratched metal and bark than
// on glass.
#include "gtest/gtest.h"
#include "tests/sim/camera/orb_cells.h"
#include "sim/camera/renderer.h"
#include "sim/geometry/pose.h"
#include "sim/spec/defaults.h"
#include "sim/world/scene.h"

namespace uavrecon::camera {
namespace {

// Keypoints on the object, counted once per occupied 16x16-pixel cell, so clusters count once.
int WellSpreadObjectKeypoints(uavrecon::v1::TextureKind kind) {
  auto spec = spec::DefaultMissionSpec();
  spec.mutable_scene()->mutable_texture()->set_kind(kind);
  auto scene = world::Scene::Create(spec.scene(), spec.seed());
  auto renderer = StereoRenderer::Create(spec.camera(), scene->get(), spec.seed());
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  T_world_body.translation() = Eigen::Vector3d(4.0, 0.0, 2.0);  // 3 m from the surface
  T_world_body.linear() = geometry::BodyRotationFromYawPitch(geometry::YawFacingAxis(T_world_body.translation()), 0);
  return OccupiedObjectOrbCells(**renderer, T_world_body);
}

TEST(TextureRichnessTest, MetalAndBarkHaveFourTimesTheCornersOfGlass) {
  const int metal = WellSpreadObjectKeypoints(uavrecon::v1::SCRATCHED_METAL);
  const int bark = WellSpreadObjectKeypoints(uavrecon::v1::BARK);
  const int glass = WellSpreadObjectKeypoints(uavrecon::v1::GLASS);
  const int brick = WellSpreadObjectKeypoints(uavrecon::v1::BRICK);
  const int plywood = WellSpreadObjectKeypoints(uavrecon::v1::PLYWOOD);
  RecordProperty("cells_metal", metal);
  RecordProperty("cells_bark", bark);
  RecordProperty("cells_glass", glass);
  RecordProperty("cells_brick", brick);
  RecordProperty("cells_plywood", plywood);
  std::cout << "occupied 16px cells with ORB keypoints on the object: metal " << metal << ", bark "
            << bark << ", brick " << brick << ", plywood " << plywood << ", glass " << glass << "\n";
  EXPECT_GE(metal, 4 * std::max(glass, 1));
  EXPECT_GE(bark, 4 * std::max(glass, 1));
  // Corner-rich textures cover most of the object's ~230 cells.
  EXPECT_GT(metal, 100);
  EXPECT_GT(bark, 100);
}

}  // namespace
}  // namespace uavrecon::camera
