// The analytic cylinder and dome (sim/camera/round_object.h): single rays against known
// answers, and whole images against the same scene cast through Embree and the 720-segment
// mesh, which they replace in the renderer (issue 20).
#include "sim/camera/round_object.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "base/cpu_features.h"
#include "gtest/gtest.h"
#include "sim/camera/renderer.h"
#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"
#include "sim/spec/defaults.h"
#include "sim/world/scene.h"
#include "sim/world/shapes.h"

namespace uavrecon::camera::internal {
namespace {

constexpr double kPi = std::numbers::pi;

// The round object of the default scene with `shape` and the given radius and wall height.
RoundObject Round(uavrecon::v1::ObjectShape shape, double radius_m, double wall_height_m) {
  auto spec = spec::DefaultMissionSpec().scene();
  spec.mutable_object()->set_shape(shape);
  spec.mutable_object()->mutable_cylinder()->set_radius_m(radius_m);
  spec.mutable_object()->mutable_cylinder()->set_height_m(wall_height_m);
  spec.mutable_object()->mutable_dome()->set_radius_m(radius_m);
  spec.mutable_object()->mutable_dome()->set_wall_height_m(wall_height_m);
  return *RoundObjectOf(spec);
}
RoundObject Cylinder(double radius_m, double height_m) { return Round(uavrecon::v1::CYLINDER, radius_m, height_m); }
RoundObject Dome(double radius_m, double wall_height_m) { return Round(uavrecon::v1::DOME, radius_m, wall_height_m); }

TEST(RoundObjectTest, AngleAboutZAgreesWithAtan2EverywhereAndKeepsTheSeamAtZero) {
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double angle = 2 * kPi * i / 200000 + 1e-7 * (i % 7);
    const double radius = 0.01 + 0.5 * (i % 13);
    const double x = radius * std::cos(angle), y = radius * std::sin(angle);
    double expected = std::atan2(y, x);
    if (expected < 0) expected += 2 * kPi;
    double error = std::abs(AngleAboutZ(x, y) - expected);
    error = std::min(error, 2 * kPi - error);  // 0 and 2 pi are the same direction
    worst = std::max(worst, error);
  }
  EXPECT_LT(worst, 1e-11);
  EXPECT_EQ(AngleAboutZ(1, 0), 0.0);
  EXPECT_EQ(AngleAboutZ(1, -0.0), 0.0);
  EXPECT_EQ(AngleAboutZ(0, 0), 0.0);
  EXPECT_NEAR(AngleAboutZ(0, 1), kPi / 2, 1e-15);
  EXPECT_NEAR(AngleAboutZ(-1, 0), kPi, 1e-15);
  EXPECT_NEAR(AngleAboutZ(1, -1e-9), 2 * kPi - 1e-9, 1e-15);
}

TEST(RoundObjectTest, OnlyTheCylinderAndTheDomeAreRound) {
  auto spec = spec::DefaultMissionSpec().scene();
  EXPECT_TRUE(RoundObjectOf(spec).has_value());  // the default is the cylinder
  spec.mutable_object()->set_shape(uavrecon::v1::CUBOID);
  EXPECT_FALSE(RoundObjectOf(spec).has_value());
  spec.mutable_object()->set_shape(uavrecon::v1::MESH);
  EXPECT_FALSE(RoundObjectOf(spec).has_value());
}

TEST(RoundObjectTest, ARayAtTheWallHitsItWithTheMeshesSurfaceCoordinates) {
  const RoundObject cylinder = Cylinder(1.0, 4.5);
  const float origin[3] = {0.0f, 5.0f, 2.0f};
  const RoundHit hit = IntersectRoundObject(cylinder, origin, 0.0f, -1.0f, 0.0f);
  EXPECT_FLOAT_EQ(hit.t, 4.0f);
  EXPECT_NEAR(hit.surface.normal[0], 0.0, 1e-7);
  EXPECT_FLOAT_EQ(hit.surface.normal[1], 1.0f);
  EXPECT_FLOAT_EQ(hit.surface.normal[2], 0.0f);
  // A quarter turn about z: u = SeamlessRadius * pi / 2, v = height.
  EXPECT_NEAR(hit.surface.u_m, world::SeamlessRadius(1.0, 1.0) * kPi / 2, 1e-6);
  EXPECT_FLOAT_EQ(hit.surface.v_m, 2.0f);
}

TEST(RoundObjectTest, JustBelowTheSeamUIsAWholeTurn) {
  const RoundObject cylinder = Cylinder(1.0, 4.5);
  const float origin[3] = {5.0f, -1e-3f, 1.0f};
  const RoundHit hit = IntersectRoundObject(cylinder, origin, -1.0f, 0.0f, 0.0f);
  ASSERT_LT(hit.t, kInf);
  EXPECT_NEAR(hit.surface.u_m, cylinder.u_radius_m * 2 * kPi, 2e-3);
}

TEST(RoundObjectTest, TheCylinderTopIsAFlatDiskWithPlanarCoordinates) {
  const RoundObject cylinder = Cylinder(1.0, 4.5);
  const float origin[3] = {0.3f, -0.2f, 10.0f};
  const RoundHit hit = IntersectRoundObject(cylinder, origin, 0.0f, 0.0f, -1.0f);
  EXPECT_FLOAT_EQ(hit.t, 5.5f);
  EXPECT_FLOAT_EQ(hit.surface.normal[2], 1.0f);
  EXPECT_FLOAT_EQ(hit.surface.u_m, 0.3f);
  EXPECT_FLOAT_EQ(hit.surface.v_m, -0.2f);
}

TEST(RoundObjectTest, TheDomeTopIsAHemisphereWithArcLengthV) {
  const RoundObject dome = Dome(1.0, 3.5);
  const float origin[3] = {0.0f, 0.0f, 10.0f};
  const RoundHit pole = IntersectRoundObject(dome, origin, 0.0f, 0.0f, -1.0f);
  EXPECT_FLOAT_EQ(pole.t, 5.5f);  // 10 - (3.5 + 1)
  EXPECT_FLOAT_EQ(pole.surface.normal[2], 1.0f);
  EXPECT_NEAR(pole.surface.v_m, 3.5 + kPi / 2, 1e-6);
  // At 45 degrees of elevation, seen horizontally from +x.
  const float side[3] = {5.0f, 0.0f, static_cast<float>(3.5 + std::sqrt(0.5))};
  const RoundHit hit = IntersectRoundObject(dome, side, -1.0f, 0.0f, 0.0f);
  EXPECT_NEAR(hit.t, 5.0 - std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(hit.surface.v_m, 3.5 + kPi / 4, 1e-6);
  EXPECT_NEAR(hit.surface.normal[0], std::sqrt(0.5), 1e-6);
}

TEST(RoundObjectTest, RaysThatPassMissAndTheWallEndsAtItsHeight) {
  const RoundObject cylinder = Cylinder(1.0, 4.5);
  const float beside[3] = {5.0f, 1.01f, 2.0f};
  EXPECT_EQ(IntersectRoundObject(cylinder, beside, -1.0f, 0.0f, 0.0f).t, kInf);
  const float above[3] = {5.0f, 0.0f, 4.6f};
  EXPECT_EQ(IntersectRoundObject(cylinder, above, -1.0f, 0.0f, 0.0f).t, kInf);
  const float behind[3] = {5.0f, 0.0f, 2.0f};
  EXPECT_EQ(IntersectRoundObject(cylinder, behind, 1.0f, 0.0f, 0.0f).t, kInf);  // t < 0 only
}

// Rows of rays that fan across the object (wall, top, rim, grazing, misses, from outside,
// inside and above), odd spans so that the last rays go alone, for the cylinder, the dome and
// a dome without wall; `row_kernel` fills each row, and every ray must get the single ray's
// bits (compared with memcmp).
using RowKernel = void (*)(const RoundObject&, const float[3], const float*, const float*, const float*, int, int,
                           float*, RowSurfaces*);
void ExpectTheRowGivesEachRaysBits(RowKernel row_kernel) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> position(-6.0f, 6.0f), height(-0.5f, 7.0f), slope(-1.5f, 1.5f);
  int wall = 0, top = 0, misses = 0;
  for (const RoundObject& object : {Cylinder(1.0, 4.5), Dome(1.3, 2.0), Dome(0.8, 0.0), Cylinder(2.0, 0.5)}) {
    for (int row = 0; row < 200; ++row) {
      float origin[3] = {position(rng), position(rng), height(rng)};
      if (row % 10 == 0) {  // sometimes inside the wall
        origin[0] = 0.2f;
        origin[1] = -0.1f;
      }
      const int width = 41 + row % 4;
      std::vector<float> dx(width), dy(width), dz(width);
      // Aim at the axis with a spread across the row, so that the row crosses the silhouette.
      const float aim_x = -origin[0], aim_y = -origin[1], aim_z = slope(rng);
      for (int x = 0; x < width; ++x) {
        const float across = (x - width / 2) * 0.03f;
        dx[x] = aim_x - across * aim_y;
        dy[x] = aim_y + across * aim_x;
        dz[x] = x == 7 ? 0.0f : aim_z;  // a level ray too
      }
      const int x0 = row % 3, x1 = width - row % 2;
      std::vector<float> t(width, -1.0f);
      RowSurfaces surface(width);
      row_kernel(object, origin, dx.data(), dy.data(), dz.data(), x0, x1, t.data(), &surface);
      for (int x = x0; x < x1; ++x) {
        const RoundHit expected = IntersectRoundObject(object, origin, dx[x], dy[x], dz[x]);
        ASSERT_EQ(std::memcmp(&t[x], &expected.t, sizeof(float)), 0) << "row " << row << " x " << x;
        if (expected.t == kInf) {
          ++misses;
          continue;
        }
        ++(expected.surface.normal[2] == 0.0f ? wall : top);
        const ObjectSurface got = surface.Surface(x);
        ASSERT_EQ(std::memcmp(&got, &expected.surface, sizeof(ObjectSurface)), 0) << "row " << row << " x " << x;
      }
      if (x0 > 0) {
        EXPECT_EQ(t[0], -1.0f);  // outside the span: untouched
      }
    }
  }
  printf("%d wall hits, %d on the top (disk or hemisphere), %d misses\n", wall, top, misses);
  EXPECT_GT(wall, 3000);
  EXPECT_GT(top, 1000);
  EXPECT_GT(misses, 2000);
}

// A kernel's lanes, and the scalar loop for what is left.
template <int (*kKernel)(const RoundObject&, const float[3], const float*, const float*, const float*, int, int,
                         float*, const SurfaceColumns&)>
void KernelThenScalar(const RoundObject& object, const float origin[3], const float* dx, const float* dy,
                      const float* dz, int x0, int x1, float* t, RowSurfaces* surface) {
  for (int x = kKernel(object, origin, dx, dy, dz, x0, x1, t, surface->Columns()); x < x1; ++x) {
    const RoundHit hit = IntersectRoundObject(object, origin, dx[x], dy[x], dz[x]);
    t[x] = hit.t;
    if (hit.t < kInf) surface->Set(x, hit.surface);
  }
}

TEST(RoundObjectTest, TheRowGivesEachRaysBits) { ExpectTheRowGivesEachRaysBits(&IntersectRoundObjectRow); }

TEST(RoundObjectTest, TheSse41KernelGivesEachRaysBits) {
  ExpectTheRowGivesEachRaysBits(&KernelThenScalar<&IntersectRoundObjectRowSse41>);
}

TEST(RoundObjectTest, TheAvx2KernelGivesEachRaysBits) {
  if (!base::CpuHasAvx2()) GTEST_SKIP() << "this CPU has no AVX2";
  ExpectTheRowGivesEachRaysBits(&KernelThenScalar<&IntersectRoundObjectRowAvx2>);
}

// Whole images: the analytic surface against Embree and the mesh, from near and far, level and
// from above. The mesh lies inside the true surface by <= 9.5 um and interpolates u along
// chords, so the two differ only at silhouette pixels and by rounding of the texture lookup.
class RoundAgainstMeshTest : public ::testing::TestWithParam<uavrecon::v1::ObjectShape> {};

TEST_P(RoundAgainstMeshTest, ImagesMatchTheMeshRendering) {
  auto spec = spec::DefaultMissionSpec();
  spec.mutable_scene()->mutable_object()->set_shape(GetParam());
  auto scene = world::Scene::Create(spec.scene(), spec.seed());
  ASSERT_TRUE(scene.ok()) << scene.status();
  auto analytic = StereoRenderer::Create(spec.camera(), scene->get(), spec.seed());
  auto mesh = StereoRenderer::Create(spec.camera(), scene->get(), spec.seed(), true);
  ASSERT_TRUE(analytic.ok() && mesh.ok());
  for (const Eigen::Vector3d& position :
       {Eigen::Vector3d(2.2, 0.3, 1.5), Eigen::Vector3d(-3.0, 3.0, 4.0), Eigen::Vector3d(0.5, -8.0, 7.0)}) {
    Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
    T_world_body.translation() = position;
    T_world_body.linear() = geometry::BodyRotationFromYawPitch(geometry::YawFacingAxis(position),
                                                               geometry::DegToRad(position.z() > 3 ? 25.0 : 0.0));
    const Eigen::Isometry3d T_world_camera = T_world_body * (*analytic)->T_body_camera();
    RenderedView a, m;
    (*analytic)->RenderView(T_world_camera, true, 0, &a);
    (*mesh)->RenderView(T_world_camera, true, 0, &m);
    const int pixels = a.image.rows * a.image.cols;
    const int object_pixels = cv::countNonZero(m.surface_class == static_cast<uint8_t>(SurfaceClass::kObject));
    EXPECT_GT(object_pixels, 10000);
    const int other_class = cv::countNonZero(a.surface_class != m.surface_class);
    cv::Mat difference;
    cv::absdiff(a.image, m.image, difference);
    const int off_by_more_than_two = cv::countNonZero(difference > 2);
    // Depth: the mesh lies 9.5 um inside, which along a ray at incidence angle a is 9.5 um /
    // cos(a): millimetres where rays graze the wall at the silhouette, micrometres elsewhere.
    int shared = 0, deeper_than_0p1_mm = 0;
    double worst_depth_m = 0;
    for (int y = 0; y < a.image.rows; ++y) {
      for (int x = 0; x < a.image.cols; ++x) {
        if (a.surface_class.at<uint8_t>(y, x) != static_cast<uint8_t>(SurfaceClass::kObject) ||
            m.surface_class.at<uint8_t>(y, x) != static_cast<uint8_t>(SurfaceClass::kObject)) {
          continue;
        }
        const double difference_m = std::abs(a.depth_m.at<float>(y, x) - m.depth_m.at<float>(y, x));
        worst_depth_m = std::max(worst_depth_m, difference_m);
        deeper_than_0p1_mm += difference_m > 1e-4;
        ++shared;
      }
    }
    // Silhouette pixels only: the outline is ~2,000 of the 307,200.
    EXPECT_LT(other_class, pixels / 1000) << position.transpose();
    EXPECT_LT(off_by_more_than_two, object_pixels / 200) << position.transpose();
    EXPECT_LT(cv::mean(difference)[0], 0.2) << position.transpose();
    // Past 0.1 mm needs cos(a) < 0.095, a > 84.5 deg: ~0.5% of a wall's width in the image.
    EXPECT_LT(deeper_than_0p1_mm, shared / 100) << position.transpose();
    EXPECT_LT(worst_depth_m, 5e-3) << position.transpose();
    RecordProperty("worst_depth_difference_m", std::to_string(worst_depth_m));
  }
}

INSTANTIATE_TEST_SUITE_P(CylinderAndDome, RoundAgainstMeshTest,
                         ::testing::Values(uavrecon::v1::CYLINDER, uavrecon::v1::DOME));

}  // namespace
}  // namespace uavrecon::camera::internal
