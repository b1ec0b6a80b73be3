// The intensity centroid's vector forms (SSE2, and AVX2 where the CPU has it) against its
// scalar form on noise (every sum term matters), on saturated blocks (the largest sums) and at
// the nearest allowed centres.
#include "sim/slam/intensity_centroid.h"

#include <opencv2/core.hpp>

#include "gtest/gtest.h"

namespace uavrecon::slam {
namespace {

TEST(IntensityCentroidTest, VectorMomentsEqualTheScalarOnes) {
  cv::Mat noise(80, 90, CV_8UC1);
  cv::randu(noise, 0, 256);
  cv::Mat blocks(80, 90, CV_8UC1, cv::Scalar(0));
  blocks(cv::Rect(45, 0, 45, 80)).setTo(255);
  blocks(cv::Rect(0, 30, 90, 10)).setTo(255);
  const IntensityCentroid centroid;
  const int edge = IntensityCentroid::kHalfPatch + 1;
  int nonzero = 0;
  for (const cv::Mat& image : {noise, blocks}) {
    for (int y = edge; y + IntensityCentroid::kHalfPatch < image.rows; ++y) {
      for (int x = edge; x + IntensityCentroid::kHalfPatch < image.cols; ++x) {
        const IntensityCentroid::Moments expected = centroid.OfScalar(image, x, y);
        const IntensityCentroid::Moments got = centroid.Of(image, x, y);
        ASSERT_EQ(got.m10, expected.m10) << x << ", " << y;
        ASSERT_EQ(got.m01, expected.m01) << x << ", " << y;
        const IntensityCentroid::Moments sse2 = centroid.OfSse2(image, x, y);
        ASSERT_EQ(sse2.m10, expected.m10) << x << ", " << y;
        ASSERT_EQ(sse2.m01, expected.m01) << x << ", " << y;
        nonzero += expected.m10 != 0 && expected.m01 != 0 ? 1 : 0;
      }
    }
  }
  EXPECT_GT(nonzero, 3000);
}

// A bright half to the right (+x) and below (+y) gives positive moments.
TEST(IntensityCentroidTest, MomentsPointAtTheBrightSide) {
  cv::Mat image(40, 40, CV_8UC1, cv::Scalar(0));
  image(cv::Rect(20, 20, 20, 20)).setTo(200);
  const IntensityCentroid::Moments m = IntensityCentroid().Of(image, 20, 20);
  EXPECT_GT(m.m10, 0);
  EXPECT_GT(m.m01, 0);
}

}  // namespace
}  // namespace uavrecon::slam
