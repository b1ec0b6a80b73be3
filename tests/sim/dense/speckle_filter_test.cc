// FilterSpeckles against cv::filterSpeckles itself, byte for byte: random piecewise maps with
// holes and noise over a range of blob sizes and steps, blobs of exactly the size limit and
// one pixel more, and block matching's output on a rendered pair.
#include "sim/dense/speckle_filter.h"

#include <random>

#include <opencv2/calib3d.hpp>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "sim/dense/block_matcher.h"
#include "tests/sim/dense/facing_views.h"

namespace uavrecon::dense {
namespace {

constexpr int16_t kNone = -16;

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

void ExpectOpenCvsBytes(const cv::Mat& disparity, int max_size, int max_difference) {
  cv::Mat expected = disparity.clone(), ours = disparity.clone();
  cv::filterSpeckles(expected, kNone, max_size, max_difference);
  FilterSpeckles(kNone, max_size, max_difference, &ours);
  ASSERT_TRUE(SameBytes(ours, expected)) << disparity.cols << "x" << disparity.rows << " size " << max_size
                                         << " difference " << max_difference << ": "
                                         << cv::countNonZero(ours != expected) << " pixels differ";
}

// Patches of random size and level, a noisy slope inside some, holes, and isolated pixels.
cv::Mat RandomDisparity(int width, int height, uint32_t seed) {
  std::mt19937 rng(seed);
  cv::Mat d(height, width, CV_16SC1, cv::Scalar(kNone));
  std::uniform_int_distribution<int> x_of(0, width - 1), y_of(0, height - 1), side(1, 30), level(0, 1000),
      noise(-20, 20), coin(0, 3);
  for (int patch = 0; patch < width * height / 60; ++patch) {
    const int x0 = x_of(rng), y0 = y_of(rng), w = side(rng), h = side(rng), base = level(rng), kind = coin(rng);
    for (int y = y0; y < std::min(height, y0 + h); ++y) {
      for (int x = x0; x < std::min(width, x0 + w); ++x) {
        const int value = kind == 0 ? kNone : kind == 1 ? base : base + (x - x0) * 3 + noise(rng);
        d.at<int16_t>(y, x) = static_cast<int16_t>(value);
      }
    }
  }
  return d;
}

TEST(SpeckleFilterTest, GivesOpenCvsBytesOnRandomMaps) {
  uint32_t seed = 0;
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(7, 1), cv::Size(1, 9), cv::Size(37, 23), cv::Size(160, 120)}) {
    for (int max_size : {0, 1, 5, 100, 1000}) {
      for (int max_difference : {0, 1, 16, 40}) {
        ExpectOpenCvsBytes(RandomDisparity(size.width, size.height, ++seed), max_size, max_difference);
      }
    }
  }
}

TEST(SpeckleFilterTest, ABlobOfTheLimitGoesAndOneOfAPixelMoreStays) {
  cv::Mat d(30, 60, CV_16SC1, cv::Scalar(kNone));
  d(cv::Rect(2, 2, 10, 10)).setTo(100);   // 100 px
  d(cv::Rect(20, 2, 10, 10)).setTo(200);  // 100 px and one more below
  d.at<int16_t>(12, 25) = 210;
  d(cv::Rect(40, 2, 10, 10)).setTo(300);  // 100 px and a neighbour too far off to join
  d.at<int16_t>(12, 45) = 400;
  ExpectOpenCvsBytes(d, 100, 16);
  cv::Mat ours = d.clone();
  FilterSpeckles(kNone, 100, 16, &ours);
  EXPECT_EQ(ours.at<int16_t>(5, 5), kNone);
  EXPECT_EQ(ours.at<int16_t>(5, 25), 200);
  EXPECT_EQ(ours.at<int16_t>(5, 45), kNone);
}

TEST(SpeckleFilterTest, GivesOpenCvsBytesOnBlockMatchingOfARenderedPair) {
  const testing::DefaultSceneCamera made = testing::MakeDefaultSceneCamera();
  const camera::StereoFrame frame =
      testing::RenderFacingAxis(*made.renderer, Eigen::Vector3d(2.5, 0, 1.5), 0.1, 0, false).frame;
  const cv::Mat disparity = MatchBlocks(frame.left, frame.right, BlockMatchOptions{});
  for (int max_size : {20, 100, 400}) ExpectOpenCvsBytes(disparity, max_size, 16);
}

}  // namespace
}  // namespace uavrecon::dense
