// Dense stereo depth on rendered pairs of the reference scene, against the renderer's true
// depth of the left image.
#include "sim/dense/stereo_depth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "gtest/gtest.h"
#include "tests/sim/dense/facing_views.h"

namespace uavrecon::dense {
namespace {

struct Pair {
  geometry::StereoCameraModel camera;
  camera::StereoFrame frame;
};

// The default scene (scratched-metal cylinder of radius 1 m) seen from `distance_m` from
// its axis at height `z_m`, looking at the axis.
Pair RenderPair(double distance_m, double z_m) {
  const testing::DefaultSceneCamera made = testing::MakeDefaultSceneCamera();
  return {made.renderer->intrinsics(),
          testing::RenderFacingAxis(*made.renderer, Eigen::Vector3d(distance_m, 0, z_m), 0.0, 0, true).frame};
}

struct DepthErrors {
  double coverage = 0;        // share of the pixels in range that got a depth
  double median_m = 0, p95_m = 0;
  double within_5cm = 0;      // share of the depths given within 5 cm of the truth
};

// Over the pixels whose true depth lies in [near_m, far_m].
DepthErrors Compare(const cv::Mat& depth, const cv::Mat& truth, double near_m, double far_m) {
  std::vector<double> errors;
  int in_range = 0;
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const float t = truth.at<float>(y, x);
      if (!(t >= near_m && t <= far_m)) continue;
      ++in_range;
      const float d = depth.at<float>(y, x);
      if (d > 0) errors.push_back(std::abs(d - t));
    }
  }
  DepthErrors e;
  if (in_range == 0 || errors.empty()) return e;
  e.coverage = static_cast<double>(errors.size()) / in_range;
  e.within_5cm = std::count_if(errors.begin(), errors.end(), [](double v) { return v <= 0.05; }) /
                 static_cast<double>(errors.size());
  std::sort(errors.begin(), errors.end());
  e.median_m = errors[errors.size() / 2];
  e.p95_m = errors[errors.size() * 95 / 100];
  return e;
}

TEST(StereoDepthTest, DepthOfTheCylinderAtInspectionRangeIsCentimetreAccurate) {
  const Pair pair = RenderPair(4.0, 2.0);  // wall 3 m away
  const auto start = std::chrono::steady_clock::now();
  auto depth = DepthFromStereo(pair.frame.left, pair.frame.right, pair.camera, StereoDepthOptions{});
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(depth.ok()) << depth.status();
  const DepthErrors e = Compare(*depth, pair.frame.left_depth_m, 2.4, 3.6);
  printf("depth 2.4-3.6 m: coverage %.3f, median %.4f m, p95 %.4f m, within 5 cm %.3f (%.1f ms)\n",
         e.coverage, e.median_m, e.p95_m, e.within_5cm, ms);
  EXPECT_GT(e.coverage, 0.85);
  EXPECT_LT(e.median_m, 0.015);
  EXPECT_LT(e.p95_m, 0.05);
  EXPECT_GT(e.within_5cm, 0.95);
}

// Share of the depths given whose pixel shows something outside [0.5, 4.4] m (sky, far
// ground) but got a depth more than 20 cm off: the nearer surface smeared over a silhouette.
double SmearedShare(const cv::Mat& depth, const cv::Mat& truth) {
  int given = 0, smeared = 0;
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const float d = depth.at<float>(y, x), t = truth.at<float>(y, x);
      if (d <= 0) continue;
      ++given;
      if (!(t >= 0.5 && t <= 4.4) && std::abs(d - t) > 0.2) ++smeared;
    }
  }
  return given > 0 ? static_cast<double>(smeared) / given : 0.0;
}

// From the top of the helix the cylinder's rim stands against the sky and far ground.
TEST(StereoDepthTest, EdgeMarginAndLeftRightCheckDropSmearedSilhouettes) {
  const Pair pair = RenderPair(4.0, 4.4);
  StereoDepthOptions raw;
  raw.edge_margin_px = 0;
  StereoDepthOptions checked = raw;
  checked.max_left_right_difference_px = 1;
  auto raw_depth = DepthFromStereo(pair.frame.left, pair.frame.right, pair.camera, raw);
  auto checked_depth = DepthFromStereo(pair.frame.left, pair.frame.right, pair.camera, checked);
  auto default_depth = DepthFromStereo(pair.frame.left, pair.frame.right, pair.camera, StereoDepthOptions{});
  ASSERT_TRUE(raw_depth.ok() && checked_depth.ok() && default_depth.ok());
  const double raw_share = SmearedShare(*raw_depth, pair.frame.left_depth_m);
  const double checked_share = SmearedShare(*checked_depth, pair.frame.left_depth_m);
  const double default_share = SmearedShare(*default_depth, pair.frame.left_depth_m);
  const double coverage = Compare(*default_depth, pair.frame.left_depth_m, 0.5, 4.4).coverage;
  printf("smeared: raw %.4f, left-right checked %.4f, default (edge margin) %.4f; coverage %.3f\n",
         raw_share, checked_share, default_share, coverage);
  EXPECT_GT(raw_share, 0.02);
  EXPECT_LT(checked_share, raw_share);
  EXPECT_LT(default_share, 0.01);
  EXPECT_GT(coverage, 0.85);
}

TEST(StereoDepthTest, NoDepthBeyondTheTrustedRange) {
  const Pair pair = RenderPair(6.0, 1.0);  // wall 5 m away: beyond the range
  StereoDepthOptions options;
  options.max_depth_m = 4.0;
  auto depth = DepthFromStereo(pair.frame.left, pair.frame.right, pair.camera, options);
  ASSERT_TRUE(depth.ok()) << depth.status();
  double max_depth = 0;
  cv::minMaxLoc(*depth, nullptr, &max_depth);
  EXPECT_LE(max_depth, 4.0);
  EXPECT_GT(max_depth, 3.5);  // the ground between the camera and the wall is in range
  EXPECT_GT(cv::countNonZero(*depth), 10000);
}

TEST(StereoDepthTest, SameImagesGiveTheSameDepthBitForBit) {
  const Pair pair = RenderPair(4.0, 2.0);
  auto a = DepthFromStereo(pair.frame.left, pair.frame.right, pair.camera, StereoDepthOptions{});
  auto b = DepthFromStereo(pair.frame.left, pair.frame.right, pair.camera, StereoDepthOptions{});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(cv::norm(*a, *b, cv::NORM_INF), 0.0);
}

// The plain form of DepthFromStereo without the left-right check: OpenCV's StereoBM and
// speckle filter, the edge test pixel by pixel, a division per depth. Ours gives its bytes.
cv::Mat ReferenceDepth(const cv::Mat& left, const cv::Mat& right, const geometry::StereoCameraModel& camera,
                       const StereoDepthOptions& o) {
  cv::Ptr<cv::StereoBM> matcher = cv::StereoBM::create(o.num_disparities, o.block_size_px);
  matcher->setUniquenessRatio(o.uniqueness_ratio_percent);
  matcher->setTextureThreshold(o.texture_threshold);
  matcher->setSpeckleWindowSize(0);
  cv::Mat d;
  matcher->compute(left, right, d);
  cv::filterSpeckles(d, -16, o.speckle_window_px, o.speckle_range_px * 16);
  cv::Mat edge(d.size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < d.rows; ++y) {
    for (int x = 0; x < d.cols; ++x) {
      const int v = d.at<int16_t>(y, x);
      bool is_edge = v <= 0;
      for (const cv::Point n : {cv::Point(x - 1, y), cv::Point(x + 1, y), cv::Point(x, y - 1), cv::Point(x, y + 1)}) {
        const int w = d.at<int16_t>(std::clamp(n.y, 0, d.rows - 1), std::clamp(n.x, 0, d.cols - 1));
        if (w > 0 && std::abs(w - v) > 16) is_edge = true;
      }
      edge.at<uint8_t>(y, x) = is_edge ? 1 : 0;
    }
  }
  const int side = 2 * o.edge_margin_px + 1;
  cv::dilate(edge, edge, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side)));
  d.setTo(-16, edge);
  cv::Mat depth(d.size(), CV_32FC1, cv::Scalar(0));
  for (int y = 0; y < d.rows; ++y) {
    for (int x = 0; x < d.cols; ++x) {
      const int v = d.at<int16_t>(y, x);
      if (v <= 0) continue;
      const double z = camera.bf() * 16 / v;
      if (z >= o.min_depth_m && z <= o.max_depth_m) depth.at<float>(y, x) = static_cast<float>(z);
    }
  }
  return depth;
}

TEST(StereoDepthTest, GivesTheBytesOfOpenCvsMatcherAndThePlainFilters) {
  const Pair near = RenderPair(2.5, 1.5), far = RenderPair(4.0, 2.0);
  for (const Pair* pair : {&near, &far}) {
    for (int margin : {1, 5}) {
      StereoDepthOptions options;
      options.edge_margin_px = margin;
      auto depth = DepthFromStereo(pair->frame.left, pair->frame.right, pair->camera, options);
      ASSERT_TRUE(depth.ok());
      const cv::Mat expected = ReferenceDepth(pair->frame.left, pair->frame.right, pair->camera, options);
      EXPECT_EQ(cv::countNonZero(*depth != expected), 0) << "margin " << margin;
      EXPECT_GT(cv::countNonZero(expected), 10000);
    }
  }
}

TEST(StereoDepthTest, RejectsBadOptionsAndImagesNamingTheField) {
  const Pair pair = RenderPair(4.0, 2.0);
  StereoDepthOptions options;
  options.num_disparities = 60;
  auto depth = DepthFromStereo(pair.frame.left, pair.frame.right, pair.camera, options);
  ASSERT_FALSE(depth.ok());
  EXPECT_NE(depth.status().message().find("num_disparities = 60"), std::string::npos);
  options = StereoDepthOptions{};
  options.block_size_px = 4;
  EXPECT_NE(ValidateStereoDepthOptions(options).message().find("block_size_px"), std::string::npos);
  options = StereoDepthOptions{};
  options.max_depth_m = options.min_depth_m;
  EXPECT_NE(ValidateStereoDepthOptions(options).message().find("max_depth_m"), std::string::npos);
  cv::Mat small(10, 10, CV_8UC1, cv::Scalar(0));
  auto wrong = DepthFromStereo(small, small, pair.camera, StereoDepthOptions{});
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.status().message().find("10x10"), std::string::npos);
  // A block as large as a side of the images (which StereoBM would throw on) is an error.
  geometry::StereoCameraModel tiny = pair.camera;
  tiny.width_px = 40;
  tiny.height_px = 21;
  cv::Mat tiny_image(21, 40, CV_8UC1, cv::Scalar(0));
  options = StereoDepthOptions{};
  options.block_size_px = 21;
  auto too_large = DepthFromStereo(tiny_image, tiny_image, tiny, options);
  ASSERT_FALSE(too_large.ok());
  EXPECT_NE(too_large.status().message().find("block_size_px = 21"), std::string::npos);
}

}  // namespace
}  // namespace uavrecon::dense
