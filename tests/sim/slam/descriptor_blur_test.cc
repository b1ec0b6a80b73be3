// BlurForDescriptors against cv::GaussianBlur itself, byte for byte, through each of its
// kernels: noise (every value, both extremes next to each other), saturated and empty images
// (the largest and smallest sums), and every size from the smallest the kernels take up to
// several vector blocks plus each possible tail, and the ORB pyramid's own level sizes; and
// the same bytes when only some columns of each row are asked for.
#include "sim/slam/descriptor_blur.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "base/cpu_features.h"
#include "gtest/gtest.h"
#include "tests/sim/slam/sequence.h"

namespace uavrecon::slam {
namespace {

using internal::BlurKernel;
using testing::NoiseImage;
using testing::SameBytes;

cv::Mat OpenCvBlur(const cv::Mat& image) {
  cv::Mat out;
  cv::GaussianBlur(image, out, cv::Size(7, 7), 2, 2, cv::BORDER_REFLECT_101);
  return out;
}

std::vector<BlurKernel> KernelsHere() {
  std::vector<BlurKernel> kernels = {BlurKernel::kScalar, BlurKernel::kSse2};
  if (base::CpuHasAvx2()) kernels.push_back(BlurKernel::kAvx2);
  return kernels;
}

std::string Name(BlurKernel kernel) {
  return kernel == BlurKernel::kScalar ? "scalar" : (kernel == BlurKernel::kSse2 ? "sse2" : "avx2");
}

TEST(DescriptorBlurTest, EveryKernelGivesOpenCvsBytesAtEverySize) {
  for (int rows = 8; rows <= 24; ++rows) {
    for (int cols = 8; cols <= 60; ++cols) {
      const cv::Mat image = NoiseImage(rows, cols, static_cast<uint32_t>(rows * 100 + cols));
      const cv::Mat expected = OpenCvBlur(image);
      for (BlurKernel kernel : KernelsHere()) {
        ASSERT_TRUE(SameBytes(internal::BlurForDescriptorsWith(image, kernel), expected))
            << Name(kernel) << " " << cols << "x" << rows;
      }
    }
  }
}

TEST(DescriptorBlurTest, EveryKernelGivesOpenCvsBytesOnPyramidLevels) {
  // The ORB pyramid of a 640x480 image: 8 levels, scale 1.2 (orb_extractor.cc).
  for (int level = 0; level < 8; ++level) {
    const double scale = std::pow(1.2, level);
    const cv::Mat image = NoiseImage(static_cast<int>(std::lround(480 / scale)),
                                static_cast<int>(std::lround(640 / scale)), 11 + level);
    cv::Mat smooth;
    cv::GaussianBlur(image, smooth, cv::Size(5, 5), 1.5);
    for (const cv::Mat& input : {image, smooth}) {
      const cv::Mat expected = OpenCvBlur(input);
      for (BlurKernel kernel : KernelsHere()) {
        EXPECT_TRUE(SameBytes(internal::BlurForDescriptorsWith(input, kernel), expected))
            << Name(kernel) << " level " << level;
      }
      EXPECT_TRUE(SameBytes(BlurForDescriptors(input), expected)) << "level " << level;
    }
  }
}

TEST(DescriptorBlurTest, ExtremeImagesKeepTheirValues) {
  // All 255 gives the largest sums (255 * 128 per pass); alternating 0 and 255 the largest
  // differences between neighbouring lanes.
  const cv::Mat full(31, 47, CV_8UC1, cv::Scalar(255));
  cv::Mat stripes(31, 47, CV_8UC1);
  for (int y = 0; y < stripes.rows; ++y) {
    for (int x = 0; x < stripes.cols; ++x) stripes.at<uint8_t>(y, x) = static_cast<uint8_t>(((x + y) % 2) * 255);
  }
  for (BlurKernel kernel : KernelsHere()) {
    const cv::Mat blurred_full = internal::BlurForDescriptorsWith(full, kernel);
    EXPECT_EQ(cv::countNonZero(blurred_full != 255), 0) << Name(kernel);
    EXPECT_TRUE(SameBytes(blurred_full, OpenCvBlur(full))) << Name(kernel);
    EXPECT_TRUE(SameBytes(internal::BlurForDescriptorsWith(stripes, kernel), OpenCvBlur(stripes))) << Name(kernel);
  }
}

// Whether `blurred` has `expected`'s bytes at every pixel of `spans`; names the first that
// differs.
::testing::AssertionResult SameBytesInSpans(const cv::Mat& blurred, const cv::Mat& expected,
                                            const std::vector<ColumnSpan>& spans) {
  for (int y = 0; y < expected.rows; ++y) {
    for (int x = spans[y].begin; x < spans[y].end; ++x) {
      if (blurred.at<uint8_t>(y, x) != expected.at<uint8_t>(y, x)) {
        return ::testing::AssertionFailure() << "pixel (" << x << ", " << y << ") of span [" << spans[y].begin
                                             << ", " << spans[y].end << ")";
      }
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(DescriptorBlurTest, EveryKernelGivesOpenCvsBytesInSpans) {
  // Random spans on images of several widths: empty rows (alone and in runs, so that some
  // source rows are never summed), spans touching either border or both, spans narrower than
  // a vector block and ones just wider, and rows whose neighbours' spans are far apart.
  std::mt19937 rng(7);
  for (int cols : {8, 23, 40, 61, 160, 533}) {
    for (int trial = 0; trial < 40; ++trial) {
      const int rows = 8 + static_cast<int>(rng() % 40);
      const cv::Mat image = NoiseImage(rows, cols, static_cast<uint32_t>(cols * 1000 + trial));
      const cv::Mat expected = OpenCvBlur(image);
      std::vector<ColumnSpan> spans(rows);
      for (ColumnSpan& span : spans) {
        switch (rng() % 6) {
          case 0: span = {0, 0}; break;
          case 1: span = {0, cols}; break;
          case 2: span = {0, 1 + static_cast<int>(rng() % cols)}; break;
          case 3: span = {static_cast<int>(rng() % cols), cols}; break;
          default: {
            const int a = static_cast<int>(rng() % cols), b = static_cast<int>(rng() % cols);
            span = {std::min(a, b), std::max(a, b) + 1};
          }
        }
      }
      for (BlurKernel kernel : KernelsHere()) {
        ASSERT_TRUE(SameBytesInSpans(internal::BlurForDescriptorsWith(image, spans, kernel), expected, spans))
            << Name(kernel) << " " << cols << "x" << rows << " trial " << trial;
      }
      ASSERT_TRUE(SameBytesInSpans(BlurForDescriptors(image, spans), expected, spans));
    }
  }
}

TEST(DescriptorBlurTest, SumSpansCoverEveryOutputRowsSevenSourceRows) {
  // Row 0's span reaches rows 0..3 (1..3 also as its reflected rows); row 9's reaches 6..9
  // and, reflected at the bottom of 10 rows, 8 again.
  std::vector<ColumnSpan> spans(10, ColumnSpan{0, 0});
  spans[0] = {2, 5};
  spans[9] = {4, 9};
  const std::vector<ColumnSpan> sums = internal::BlurSumSpans(spans, 10);
  const std::vector<std::pair<int, int>> expected = {{2, 5}, {2, 5}, {2, 5}, {2, 5}, {0, 0},
                                                     {0, 0}, {4, 9}, {4, 9}, {4, 9}, {4, 9}};
  for (int y = 0; y < 10; ++y) {
    EXPECT_EQ(sums[y].begin, expected[y].first) << "row " << y;
    EXPECT_EQ(sums[y].end, expected[y].second) << "row " << y;
  }
  spans[4] = {0, 3};  // reaches rows 1..7: hulls with both
  const std::vector<ColumnSpan> merged = internal::BlurSumSpans(spans, 10);
  EXPECT_EQ(merged[2].begin, 0);
  EXPECT_EQ(merged[2].end, 5);
  EXPECT_EQ(merged[7].begin, 0);
  EXPECT_EQ(merged[7].end, 9);
  EXPECT_EQ(merged[8].begin, 4);
}

TEST(DescriptorBlurTest, ImagesOutsideTheFastPathGoToOpenCv) {
  const cv::Mat whole = NoiseImage(40, 50, 3);
  // A submatrix (OpenCV's float path), images below 8 px a side (borders reflected twice),
  // and another type.
  const cv::Mat window = whole(cv::Rect(5, 4, 30, 20));
  const cv::Mat tiny = NoiseImage(5, 7, 4);
  cv::Mat wide;
  whole.convertTo(wide, CV_16UC1, 200);
  for (const cv::Mat& image : {window, tiny, wide}) {
    EXPECT_TRUE(SameBytes(BlurForDescriptors(image), OpenCvBlur(image))) << image.size() << " type " << image.type();
  }
}

}  // namespace
}  // namespace uavrecon::slam
