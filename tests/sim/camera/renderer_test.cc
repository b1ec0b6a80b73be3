// The renderer asserted against geometry: projection, depth, stereo disparity, determinism.
#include "sim/camera/renderer.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "gtest/gtest.h"
#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"
#include "sim/spec/defaults.h"
#include "sim/world/scene.h"
#include "sim/world/shapes.h"

namespace uavrecon::camera {
namespace {

// A vehicle at `position` facing the z axis, with `pitch_deg`.
Eigen::Isometry3d FacingAxis(const Eigen::Vector3d& position, double pitch_deg = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = position;
  T.linear() = geometry::BodyRotationFromYawPitch(geometry::YawFacingAxis(position),
                                                  geometry::DegToRad(pitch_deg));
  return T;
}

struct Rig {
  std::unique_ptr<world::Scene> scene;
  std::unique_ptr<StereoRenderer> renderer;
};

// ASSERTs that both can be made: call as ASSERT_NO_FATAL_FAILURE(MakeRig(spec, &rig)).
void MakeRig(const uavrecon::v1::MissionSpec& spec, Rig* rig) {
  auto scene = world::Scene::Create(spec.scene(), spec.seed());
  ASSERT_TRUE(scene.ok()) << scene.status();
  rig->scene = std::move(*scene);
  auto renderer = StereoRenderer::Create(spec.camera(), rig->scene.get(), spec.seed());
  ASSERT_TRUE(renderer.ok()) << renderer.status();
  rig->renderer = std::move(*renderer);
}

TEST(RendererTest, IntrinsicsFollowTheFieldOfView) {
  const auto k = IntrinsicsFromSpec(spec::DefaultMissionSpec().camera());
  EXPECT_NEAR(k.fx_px, 320.0 / std::tan(geometry::DegToRad(40.0)), 1e-9);
  EXPECT_NEAR(k.cx_px, 319.5, 1e-12);
  EXPECT_NEAR(k.cy_px, 239.5, 1e-12);
}

// A checker corner on the flat face of a cuboid is a known 3D point: the rendered corner,
// located to sub-pixel precision, sits within 0.5 px of its pinhole projection.
TEST(RendererTest, KnownSurfacePointProjectsWithinHalfAPixel) {
  auto spec = spec::DefaultMissionSpec();
  spec.mutable_scene()->mutable_object()->set_shape(uavrecon::v1::CUBOID);
  spec.mutable_scene()->mutable_texture()->set_kind(uavrecon::v1::CHECKER);
  spec.mutable_scene()->mutable_texture()->set_tile_size_m(1.0);  // 12.5 cm squares
  spec.mutable_camera()->set_edge_samples_per_pixel(1);
  Rig rig;
  ASSERT_NO_FATAL_FAILURE(MakeRig(spec, &rig));
  const Eigen::Isometry3d T_world_body = FacingAxis({3.5, 0.0, 2.0});
  StereoFrame frame;
  rig.renderer->RenderStereo(T_world_body, 0.0, 0, false, &frame);
  const Eigen::Isometry3d T_camera_world = (T_world_body * rig.renderer->T_body_camera()).inverse();

  // The +x face starts at (1, -1, 0); its u runs along +y, v along z. Corners every 0.125 m.
  int checked = 0;
  double worst_px = 0;
  for (double u : {0.75, 0.875, 1.0, 1.125, 1.25}) {
    for (double v : {1.5, 1.75, 2.0, 2.25, 2.5}) {
      const Eigen::Vector3d corner_world(1.0, -1.0 + u, v);
      const Eigen::Vector2d expected = rig.renderer->intrinsics().Project(T_camera_world * corner_world);
      std::vector<cv::Point2f> found = {cv::Point2f(expected.x() + 1.2f, expected.y() - 0.8f)};
      cv::cornerSubPix(frame.left, found, cv::Size(5, 5), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
      // cornerSubPix reports pixel-centre coordinates, as our projection does.
      const double error = std::hypot(found[0].x - expected.x(), found[0].y - expected.y());
      worst_px = std::max(worst_px, error);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 25);
  EXPECT_LT(worst_px, 0.5);
  RecordProperty("worst_corner_error_px", std::to_string(worst_px));
}

// Every pixel that sees the cylinder has a depth whose back-projected point lies on the
// analytic cylinder within 1 mm.
TEST(RendererTest, DepthMatchesAnalyticCylinderWithinOneMillimetre) {
  const auto spec = spec::DefaultMissionSpec();
  Rig rig;
  ASSERT_NO_FATAL_FAILURE(MakeRig(spec, &rig));
  const auto& k = rig.renderer->intrinsics();
  for (const Eigen::Vector3d& position : {Eigen::Vector3d(4, 0, 2), Eigen::Vector3d(-2.5, 2.5, 4.0)}) {
    const Eigen::Isometry3d T_world_camera = FacingAxis(position, 10.0) * rig.renderer->T_body_camera();
    RenderedView view;
    rig.renderer->RenderView(T_world_camera, true, 0, &view);
    int hits = 0;
    double worst_m = 0;
    for (int y = 0; y < k.height_px; ++y) {
      for (int x = 0; x < k.width_px; ++x) {
        if (view.surface_class.at<uint8_t>(y, x) != static_cast<uint8_t>(SurfaceClass::kObject)) continue;
        const double z = view.depth_m.at<float>(y, x);
        const Eigen::Vector3d p_camera((x - k.cx_px) / k.fx_px * z, (y - k.cy_px) / k.fy_px * z, z);
        worst_m = std::max(worst_m, world::CylinderDistance_m(spec.scene().object().cylinder(),
                                                              T_world_camera * p_camera));
        ++hits;
      }
    }
    EXPECT_GT(hits, 20000);
    EXPECT_LT(worst_m, 1e-3);
    RecordProperty("worst_depth_error_m", std::to_string(worst_m));
  }
}

// Block matching between the rendered left and right images finds the disparity f*b/Z.
TEST(RendererTest, StereoDisparityMatchesDepth) {
  const auto spec = spec::DefaultMissionSpec();
  Rig rig;
  ASSERT_NO_FATAL_FAILURE(MakeRig(spec, &rig));
  StereoFrame frame;
  rig.renderer->RenderStereo(FacingAxis({4, 0, 2}), 0.0, 0, true, &frame);
  auto matcher = cv::StereoSGBM::create(0, 32, 7, 8 * 49, 32 * 49, 1, 0, 10, 0, 0, cv::StereoSGBM::MODE_HH);
  cv::Mat disparity_fixed;
  matcher->compute(frame.left, frame.right, disparity_fixed);
  const auto& k = rig.renderer->intrinsics();
  std::vector<double> errors;
  for (int y = 20; y < k.height_px - 20; ++y) {
    for (int x = 40; x < k.width_px - 20; ++x) {
      const float depth = frame.left_depth_m.at<float>(y, x);
      const int16_t d = disparity_fixed.at<int16_t>(y, x);
      if (!std::isfinite(depth) || depth > 3.6 || d <= 0) continue;  // the cylinder's face
      errors.push_back(std::abs(d / 16.0 - k.Disparity_px(depth)));
    }
  }
  ASSERT_GT(errors.size(), 20000u);
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  const double median = errors[errors.size() / 2];
  EXPECT_LT(median, 0.25);
  RecordProperty("median_disparity_error_px", std::to_string(median));
}

TEST(RendererTest, SameSpecAndSeedGiveByteIdenticalImages) {
  auto spec = spec::DefaultMissionSpec();
  spec.mutable_camera()->set_noise_stddev_levels(2.0);
  Rig a, b;
  ASSERT_NO_FATAL_FAILURE(MakeRig(spec, &a));
  ASSERT_NO_FATAL_FAILURE(MakeRig(spec, &b));
  StereoFrame fa, fb, fc;
  a.renderer->RenderStereo(FacingAxis({4, 0, 2}, 10), 1.5, 15, false, &fa);
  b.renderer->RenderStereo(FacingAxis({4, 0, 2}, 10), 1.5, 15, false, &fb);
  a.renderer->RenderStereo(FacingAxis({4, 0, 2}, 10), 1.6, 16, false, &fc);
  EXPECT_EQ(cv::norm(fa.left, fb.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(fa.right, fb.right, cv::NORM_INF), 0.0);
  // A different frame index draws different noise.
  EXPECT_GT(cv::norm(fa.left, fc.left, cv::NORM_L1), 0.0);
}

// RenderView in parts (BeginView, bands of rows, FinishView), the bands on two threads in
// reverse order, gives RenderView's bytes (image, classes, depth): for the analytic cylinder,
// the cuboid through Embree, with noise, and with a band that ends at the image height.
TEST(RendererTest, ViewRenderedInBandsOnTwoThreadsEqualsRenderView) {
  for (auto shape : {uavrecon::v1::CYLINDER, uavrecon::v1::CUBOID}) {
    auto spec = spec::DefaultMissionSpec();
    spec.mutable_scene()->mutable_object()->set_shape(shape);
    spec.mutable_camera()->set_noise_stddev_levels(2.0);
    spec.mutable_camera()->set_height_px(238);  // the last band is 2 rows, not a whole tile
    Rig rig;
    ASSERT_NO_FATAL_FAILURE(MakeRig(spec, &rig));
    const StereoRenderer& renderer = *rig.renderer;
    const Eigen::Isometry3d T = FacingAxis({3.5, 0.5, 1.8}, 12) * renderer.T_body_camera();
    RenderedView whole, parts;
    renderer.RenderView(T, true, 7, &whole);
    renderer.BeginView(true, &parts);
    const int height = renderer.intrinsics().height_px, band = 12 * StereoRenderer::kViewRowAlignment;
    std::vector<int> starts;
    for (int y0 = 0; y0 < height; y0 += band) starts.push_back(y0);
    auto render_every_other = [&](int parity) {
      for (int i = static_cast<int>(starts.size()) - 1; i >= 0; --i) {
        if (i % 2 == parity) renderer.RenderViewRows(T, true, starts[i], std::min(height, starts[i] + band), &parts);
      }
    };
    std::thread other(render_every_other, 1);
    render_every_other(0);
    other.join();
    renderer.FinishView(T, 7, &parts);
    const std::string name = uavrecon::v1::ObjectShape_Name(shape);
    EXPECT_EQ(cv::norm(whole.image, parts.image, cv::NORM_INF), 0.0) << name;
    EXPECT_EQ(cv::norm(whole.surface_class, parts.surface_class, cv::NORM_INF), 0.0) << name;
    EXPECT_EQ(cv::countNonZero(whole.depth_m != parts.depth_m), 0) << name;
    EXPECT_GT(cv::countNonZero(whole.surface_class == static_cast<uint8_t>(SurfaceClass::kObject)), 5000) << name;
  }
}

// Edge anti-aliasing re-renders exactly the silhouette pixels: those whose surface class
// differs from a 4-neighbour's (the image's end pixels count as their own neighbours). Found
// here by a plain loop; the renderer's mask is vectorised. Pixels off the silhouette keep the
// one-sample render's bytes, and many silhouette pixels change. An odd width (the mask's
// vector tail and padding) and a height that is no whole number of tiles.
TEST(RendererTest, EdgeSamplesChangeExactlyTheSilhouettePixels) {
  for (auto shape : {uavrecon::v1::CYLINDER, uavrecon::v1::CUBOID}) {
    auto spec = spec::DefaultMissionSpec();
    spec.mutable_scene()->mutable_object()->set_shape(shape);
    spec.mutable_camera()->set_noise_stddev_levels(0.0);
    spec.mutable_camera()->set_width_px(301);
    spec.mutable_camera()->set_height_px(226);
    spec.mutable_camera()->set_edge_samples_per_pixel(1);
    Rig plain_rig, smooth_rig;
    ASSERT_NO_FATAL_FAILURE(MakeRig(spec, &plain_rig));
    spec.mutable_camera()->set_edge_samples_per_pixel(9);
    ASSERT_NO_FATAL_FAILURE(MakeRig(spec, &smooth_rig));
    const Eigen::Isometry3d T = FacingAxis({3.5, 0.5, 1.8}, 12) * plain_rig.renderer->T_body_camera();
    RenderedView plain, smooth;
    plain_rig.renderer->RenderView(T, false, 3, &plain);
    smooth_rig.renderer->RenderView(T, false, 3, &smooth);
    ASSERT_EQ(cv::norm(plain.surface_class, smooth.surface_class, cv::NORM_INF), 0.0);
    const cv::Mat& c = plain.surface_class;
    int silhouette = 0, changed_on = 0, changed_off = 0;
    for (int y = 0; y < c.rows; ++y) {
      for (int x = 0; x < c.cols; ++x) {
        const uint8_t v = c.at<uint8_t>(y, x);
        const bool edge = c.at<uint8_t>(std::max(y - 1, 0), x) != v || c.at<uint8_t>(std::min(y + 1, c.rows - 1), x) != v ||
                          c.at<uint8_t>(y, std::max(x - 1, 0)) != v || c.at<uint8_t>(y, std::min(x + 1, c.cols - 1)) != v;
        const bool changed = plain.image.at<uint8_t>(y, x) != smooth.image.at<uint8_t>(y, x);
        silhouette += edge;
        changed_on += edge && changed;
        changed_off += !edge && changed;
      }
    }
    const std::string name = uavrecon::v1::ObjectShape_Name(shape);
    EXPECT_EQ(changed_off, 0) << name;
    EXPECT_GT(silhouette, 300) << name;
    // About half change: where the samples average to the one-sample grey level, or the
    // classes are sky and ground alike in grey, the byte stays.
    EXPECT_GT(changed_on, silhouette / 3) << name << ": " << changed_on << " of " << silhouette;
  }
}

TEST(RendererTest, NoiseHasTheRequestedStandardDeviation) {
  auto spec = spec::DefaultMissionSpec();
  Rig clean;
  ASSERT_NO_FATAL_FAILURE(MakeRig(spec, &clean));
  spec.mutable_camera()->set_noise_stddev_levels(3.0);
  Rig noisy;
  ASSERT_NO_FATAL_FAILURE(MakeRig(spec, &noisy));
  RenderedView a, b;
  const Eigen::Isometry3d T = FacingAxis({4, 0, 2}) * clean.renderer->T_body_camera();
  clean.renderer->RenderView(T, false, 0, &a);
  noisy.renderer->RenderView(T, false, 0, &b);
  cv::Mat difference;
  cv::subtract(b.image, a.image, difference, cv::noArray(), CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(difference, mean, stddev);
  EXPECT_NEAR(mean[0], 0.0, 0.1);
  EXPECT_NEAR(stddev[0], 3.0, 0.2);  // rounding and clipping shift it slightly
}

TEST(RendererTest, EveryShapeAndAMeshFileRender) {
  const std::filesystem::path obj = std::filesystem::path(::testing::TempDir()) / "pyramid.obj";
  std::ofstream(obj) << "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nv 0 0 3\n"
                        "f 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n";
  for (auto shape : {uavrecon::v1::CYLINDER, uavrecon::v1::CUBOID, uavrecon::v1::DOME, uavrecon::v1::MESH}) {
    auto spec = spec::DefaultMissionSpec();
    spec.mutable_scene()->mutable_object()->set_shape(shape);
    spec.mutable_scene()->mutable_object()->mutable_mesh()->set_path(obj.string());
    Rig rig;
    ASSERT_NO_FATAL_FAILURE(MakeRig(spec, &rig));
    RenderedView view;
    rig.renderer->RenderView(FacingAxis({4, 0, 1.5}) * rig.renderer->T_body_camera(), false, 0, &view);
    const int object_pixels = cv::countNonZero(view.surface_class == static_cast<uint8_t>(SurfaceClass::kObject));
    EXPECT_GT(object_pixels, 15000) << uavrecon::v1::ObjectShape_Name(shape);
  }
}

TEST(RendererTest, BadCameraSettingsAreErrors) {
  auto spec = spec::DefaultMissionSpec();
  auto scene = world::Scene::Create(spec.scene(), 1);
  ASSERT_TRUE(scene.ok());
  spec.mutable_camera()->set_baseline_m(0.0);
  EXPECT_EQ(StereoRenderer::Create(spec.camera(), scene->get(), 1).status().code(),
            absl::StatusCode::kInvalidArgument);
  spec.mutable_camera()->set_baseline_m(0.1);
  spec.mutable_camera()->set_width_px(0);
  EXPECT_EQ(StereoRenderer::Create(spec.camera(), scene->get(), 1).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace uavrecon::camera
