// SilhouettePixels against its definition, written as a plain loop over tiles and pixels: the
// same pixels in the same order, on images of every small size (the vector blocks, their
// overlapped tail, the padding of the tile words, bands of fewer than 4 rows) and on a
// camera-sized one.
#include "sim/camera/silhouette.h"

#include <algorithm>
#include <random>
#include <vector>

#include "gtest/gtest.h"

namespace uavrecon::camera::internal {
namespace {

std::vector<int> PlainSilhouette(const cv::Mat& c) {
  auto at = [&](int y, int x) {
    return c.at<uint8_t>(std::clamp(y, 0, c.rows - 1), std::clamp(x, 0, c.cols - 1));
  };
  std::vector<int> pixels;
  for (int ty = 0; ty < c.rows; ty += kSilhouetteTile) {
    for (int tx = 0; tx < c.cols; tx += kSilhouetteTile) {
      for (int y = ty; y < std::min(ty + kSilhouetteTile, c.rows); ++y) {
        for (int x = tx; x < std::min(tx + kSilhouetteTile, c.cols); ++x) {
          const uint8_t v = at(y, x);
          if (at(y - 1, x) != v || at(y + 1, x) != v || at(y, x - 1) != v || at(y, x + 1) != v) {
            pixels.push_back(y * c.cols + x);
          }
        }
      }
    }
  }
  return pixels;
}

// Classes 0..2 in runs, as a render's are: each pixel repeats its left neighbour's class
// with probability `keep`.
cv::Mat Classes(int rows, int cols, double keep, std::mt19937* rng) {
  cv::Mat c(rows, cols, CV_8UC1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      c.at<uint8_t>(y, x) = x > 0 && u(*rng) < keep ? c.at<uint8_t>(y, x - 1) : static_cast<uint8_t>((*rng)() % 3);
    }
  }
  return c;
}

TEST(SilhouetteTest, EverySmallSizeGivesThePlainLoopsPixelsInOrder) {
  std::mt19937 rng(3);
  for (int rows = 1; rows <= 13; ++rows) {
    for (int cols = 1; cols <= 50; ++cols) {
      for (double keep : {0.5, 0.97}) {
        const cv::Mat c = Classes(rows, cols, keep, &rng);
        ASSERT_EQ(SilhouettePixels(c), PlainSilhouette(c)) << cols << "x" << rows << " keep " << keep;
      }
    }
  }
}

TEST(SilhouetteTest, CameraSizedImagesAndUniformOnes) {
  std::mt19937 rng(5);
  for (double keep : {0.9, 0.999}) {
    const cv::Mat c = Classes(480, 640, keep, &rng);
    const std::vector<int> pixels = SilhouettePixels(c);
    EXPECT_EQ(pixels, PlainSilhouette(c)) << "keep " << keep;
    EXPECT_GT(pixels.size(), 1000u);
  }
  // One class everywhere: no silhouette. One different pixel: it and its 4 neighbours.
  cv::Mat uniform(37, 45, CV_8UC1, cv::Scalar(1));
  EXPECT_TRUE(SilhouettePixels(uniform).empty());
  uniform.at<uint8_t>(10, 44) = 2;
  EXPECT_EQ(SilhouettePixels(uniform), PlainSilhouette(uniform));
  EXPECT_EQ(SilhouettePixels(uniform).size(), 4u);  // the pixel, left, above, below (the border repeats it)
}

}  // namespace
}  // namespace uavrecon::camera::internal
