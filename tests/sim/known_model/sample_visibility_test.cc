#include "sim/known_model/sample_visibility.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sim/geometry/pose.h"
#include "sim/spec/defaults.h"

namespace uavrecon::known_model {
namespace {
namespace v1 = ::uavrecon::v1;

geometry::StereoCameraModel Camera() {
  geometry::StereoCameraModel camera;
  camera.width_px = 640;
  camera.height_px = 480;
  camera.fx_px = camera.fy_px = 381.0;
  camera.cx_px = 319.5;
  camera.cy_px = 239.5;
  camera.baseline_m = 0.11;
  return camera;
}

// The left camera at (x, 0, z) looking along -x (at the z axis), level.
Eigen::Isometry3d LookingAtAxisFrom(double x_m, double z_m) {
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  T_world_body.translation() = Eigen::Vector3d(x_m, 0.0, z_m);
  T_world_body.linear() = geometry::BodyRotationFromYawPitch(M_PI, 0.0);
  return T_world_body * Eigen::Isometry3d(geometry::RotationBodyFromOptical());
}

class SampleVisibilityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    v1::SceneSpec scene = spec::DefaultMissionSpec().scene();  // the 1 m x 4.5 m cylinder
    scene_ = std::move(world::Scene::Create(scene, 1).value());
  }
  std::vector<int> Visible(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals,
                           const Eigen::Isometry3d& T_world_left, const SampleVisibilityOptions& options = {}) {
    return VisibleSamples(*scene_, points, normals, Camera(), T_world_left, options);
  }
  std::unique_ptr<world::Scene> scene_;
};

TEST_F(SampleVisibilityTest, TheNearSideIsSeenTheFarSideIsHidden) {
  // Wall points facing the camera at +x and the same on the far side (-x), at the camera's height.
  const std::vector<Eigen::Vector3f> points = {{1.0f, 0.0f, 2.0f}, {-1.0f, 0.0f, 2.0f}};
  const std::vector<Eigen::Vector3f> normals = {{1.0f, 0.0f, 0.0f}, {-1.0f, 0.0f, 0.0f}};
  const std::vector<int> visible = Visible(points, normals, LookingAtAxisFrom(4.0, 2.0));
  ASSERT_EQ(visible.size(), 1u);
  EXPECT_EQ(visible[0], 0);
  // Facing away is not enough to hide it: with its normal turned to the camera the far point
  // is still behind the cylinder.
  const std::vector<Eigen::Vector3f> turned = {{1.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}};
  EXPECT_EQ(Visible(points, turned, LookingAtAxisFrom(4.0, 2.0)).size(), 1u);
}

TEST_F(SampleVisibilityTest, RangeSlantAndTheStereoBandsAreRespected) {
  const std::vector<Eigen::Vector3f> point = {{1.0f, 0.0f, 2.0f}};
  const std::vector<Eigen::Vector3f> normal = {{1.0f, 0.0f, 0.0f}};
  SampleVisibilityOptions options;
  options.max_distance_m = 2.5;  // the point is 3 m away
  EXPECT_TRUE(Visible(point, normal, LookingAtAxisFrom(4.0, 2.0), options).empty());
  options = {};
  options.max_depth_m = 2.5;
  EXPECT_TRUE(Visible(point, normal, LookingAtAxisFrom(4.0, 2.0), options).empty());
  // Slanted 75 deg along the image rows (towards world y, the camera's x): beyond the 70 deg
  // default; across the rows (towards world z) 80 deg is allowed, 88 deg not (85 deg).
  auto tilted = [](double degrees, bool along_rows) {
    const float c = static_cast<float>(std::cos(degrees * M_PI / 180.0));
    const float s = static_cast<float>(std::sin(degrees * M_PI / 180.0));
    return std::vector<Eigen::Vector3f>{along_rows ? Eigen::Vector3f(c, s, 0.0f) : Eigen::Vector3f(c, 0.0f, s)};
  };
  EXPECT_TRUE(Visible(point, tilted(75.0, true), LookingAtAxisFrom(4.0, 2.0)).empty());
  EXPECT_EQ(Visible(point, tilted(65.0, true), LookingAtAxisFrom(4.0, 2.0)).size(), 1u);
  EXPECT_EQ(Visible(point, tilted(80.0, false), LookingAtAxisFrom(4.0, 2.0)).size(), 1u);
  EXPECT_TRUE(Visible(point, tilted(88.0, false), LookingAtAxisFrom(4.0, 2.0)).empty());
  // Seen in the image's left band (no StereoBM match there): a point that projects to u ~ 30.
  const double u_px = 30.0;
  const float y_m = static_cast<float>(-(u_px - 319.5) / 381.0 * 3.0);  // the camera's +x is world -y
  const std::vector<Eigen::Vector3f> left_edge = {{1.0f, -y_m, 2.0f}};
  EXPECT_TRUE(Visible(left_edge, normal, LookingAtAxisFrom(4.0, 2.0)).empty());
  options = {};
  options.left_band_px = 0.0;
  EXPECT_EQ(Visible(left_edge, normal, LookingAtAxisFrom(4.0, 2.0), options).size(), 1u);
}

}  // namespace
}  // namespace uavrecon::known_model
