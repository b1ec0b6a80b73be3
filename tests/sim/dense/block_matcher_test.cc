// MatchBlocks' AVX2 kernel against cv::StereoBM itself, byte for byte: synthetic pairs with
// a known shift (matches, ties, texture and uniqueness rejections) over every disparity count
// and block size the kernel takes, odd and even image sizes, flat and saturated images, and a
// rendered pair of the reference cylinder.
#include "sim/dense/block_matcher.h"

#include <random>
#include <string>

#include <opencv2/imgproc.hpp>

#include "absl/strings/str_cat.h"
#include "base/cpu_features.h"
#include "gtest/gtest.h"
#include "tests/sim/dense/facing_views.h"

namespace uavrecon::dense {
namespace {

using internal::BlockMatchKernel;

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

std::string Describe(const BlockMatchOptions& o, cv::Size size) {
  return absl::StrCat(size.width, "x", size.height, " disparities ", o.num_disparities, " block ",
                      o.block_size_px, " uniqueness ", o.uniqueness_ratio_percent, " texture ",
                      o.texture_threshold);
}

// A textured left image (smoothed noise, so blocks have a clear best match and some
// near-ties) and a right image that is it shifted left by a disparity that changes with the
// row band and the column, with a little noise of its own.
struct SyntheticPair {
  cv::Mat left, right;
};
SyntheticPair MakePair(int width, int height, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> value(0, 255);
  cv::Mat noise(height, width + 80, CV_8UC1);
  for (int y = 0; y < noise.rows; ++y) {
    for (int x = 0; x < noise.cols; ++x) noise.at<uint8_t>(y, x) = static_cast<uint8_t>(value(rng));
  }
  cv::GaussianBlur(noise, noise, cv::Size(5, 5), 1.2);
  SyntheticPair pair{cv::Mat(height, width, CV_8UC1), cv::Mat(height, width, CV_8UC1)};
  std::uniform_int_distribution<int> jitter(-3, 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int disparity = 3 + (y / 9) * 7 % 50 + (x > width / 2 ? 4 : 0);
      pair.left.at<uint8_t>(y, x) = noise.at<uint8_t>(y, x + 70);
      pair.right.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(noise.at<uint8_t>(y, x + 70 + disparity) + jitter(rng));
    }
  }
  return pair;
}

// Asserts that the AVX2 kernel gives StereoBM's bytes for this pair and these options.
void ExpectOpenCvsBytes(const cv::Mat& left, const cv::Mat& right, const BlockMatchOptions& options) {
  ASSERT_TRUE(internal::BlockMatchKernelCovers(options, left.size())) << Describe(options, left.size());
  const cv::Mat expected = internal::MatchBlocksWith(left, right, options, BlockMatchKernel::kOpenCv);
  const cv::Mat ours = internal::MatchBlocksWith(left, right, options, BlockMatchKernel::kAvx2);
  ASSERT_TRUE(SameBytes(ours, expected)) << Describe(options, left.size()) << ": "
                                         << cv::countNonZero(ours != expected) << " pixels differ";
}

TEST(BlockMatcherTest, Avx2GivesStereoBmsBytesForEveryDisparityCountAndBlockSize) {
  if (!base::CpuHasAvx2()) GTEST_SKIP() << "no AVX2 on this CPU: MatchBlocks runs StereoBM itself";
  const SyntheticPair pair = MakePair(161, 97, 1);
  int valid = 0;
  for (int disparities : {16, 32, 48, 64}) {
    for (int block : {5, 7, 9, 11, 15, 21}) {
      for (int uniqueness : {0, 10, 15}) {
        BlockMatchOptions options{disparities, block, uniqueness, 10};
        ExpectOpenCvsBytes(pair.left, pair.right, options);
        const cv::Mat d = MatchBlocks(pair.left, pair.right, options);
        valid += cv::countNonZero(d > 0);
      }
    }
  }
  EXPECT_GT(valid, 100000);  // the pairs give matches, not only rejections
}

TEST(BlockMatcherTest, Avx2GivesStereoBmsBytesAtOddAndEvenSizes) {
  if (!base::CpuHasAvx2()) GTEST_SKIP() << "no AVX2 on this CPU";
  uint32_t seed = 10;
  for (int height : {12, 13, 31, 80, 81, 150}) {
    for (int width : {76, 77, 95, 96, 97, 130, 203}) {
      const SyntheticPair pair = MakePair(width, height, ++seed);
      ExpectOpenCvsBytes(pair.left, pair.right, BlockMatchOptions{64, 11, 10, 10});
      ExpectOpenCvsBytes(pair.left, pair.right, BlockMatchOptions{16, 5, 15, 0});
    }
  }
}

TEST(BlockMatcherTest, Avx2GivesStereoBmsBytesForThresholdsAndFlatOrSaturatedImages) {
  if (!base::CpuHasAvx2()) GTEST_SKIP() << "no AVX2 on this CPU";
  const SyntheticPair pair = MakePair(140, 60, 7);
  for (int uniqueness : {0, 1, 50, 100}) {
    for (int texture : {0, 1, 300, 5000}) {
      ExpectOpenCvsBytes(pair.left, pair.right, BlockMatchOptions{32, 9, uniqueness, texture});
    }
  }
  // Flat images: every disparity ties (the largest wins), texture is zero.
  const cv::Mat gray(40, 120, CV_8UC1, cv::Scalar(128)), black(40, 120, CV_8UC1, cv::Scalar(0));
  ExpectOpenCvsBytes(gray, gray, BlockMatchOptions{48, 7, 0, 0});
  ExpectOpenCvsBytes(gray, black, BlockMatchOptions{48, 7, 15, 0});
  // Saturated stripes: the prefilter clamps at +-cap and the block sums reach their largest.
  cv::Mat stripes(40, 120, CV_8UC1), shifted(40, 120, CV_8UC1);
  for (int y = 0; y < stripes.rows; ++y) {
    for (int x = 0; x < stripes.cols; ++x) {
      stripes.at<uint8_t>(y, x) = (x / 2 + y) % 2 == 0 ? 255 : 0;
      shifted.at<uint8_t>(y, x) = ((x + 5) / 2 + y) % 2 == 0 ? 255 : 0;
    }
  }
  for (int block : {5, 21}) {
    ExpectOpenCvsBytes(stripes, shifted, BlockMatchOptions{64, block, 0, 0});
    ExpectOpenCvsBytes(stripes, shifted, BlockMatchOptions{64, block, 100, 10});
  }
}

TEST(BlockMatcherTest, Avx2GivesStereoBmsBytesOnARenderedPair) {
  if (!base::CpuHasAvx2()) GTEST_SKIP() << "no AVX2 on this CPU";
  const testing::DefaultSceneCamera made = testing::MakeDefaultSceneCamera();
  const camera::StereoFrame frame =
      testing::RenderFacingAxis(*made.renderer, Eigen::Vector3d(2.5, 0, 1.5), 0.1, 0, false).frame;
  ExpectOpenCvsBytes(frame.left, frame.right, BlockMatchOptions{64, 11, 10, 10});
  ExpectOpenCvsBytes(frame.left, frame.right, BlockMatchOptions{48, 15, 15, 10});
}

TEST(BlockMatcherTest, OptionsOutsideTheKernelGoToStereoBm) {
  const SyntheticPair pair = MakePair(300, 40, 3);
  for (const BlockMatchOptions& options : {BlockMatchOptions{128, 11, 10, 10}, BlockMatchOptions{64, 23, 10, 10},
                                           BlockMatchOptions{64, 11, 150, 10}}) {
    EXPECT_FALSE(internal::BlockMatchKernelCovers(options, pair.left.size())) << Describe(options, pair.left.size());
    EXPECT_TRUE(SameBytes(MatchBlocks(pair.left, pair.right, options),
                          internal::MatchBlocksWith(pair.left, pair.right, options, BlockMatchKernel::kOpenCv)));
  }
  // A block as large as the image's height is StereoBM's to reject.
  EXPECT_FALSE(internal::BlockMatchKernelCovers(BlockMatchOptions{16, 11, 10, 10}, cv::Size(100, 11)));
}

TEST(BlockMatcherTest, NoValidRegionGivesNoDisparityAnywhere) {
  if (!base::CpuHasAvx2()) GTEST_SKIP() << "no AVX2 on this CPU";
  // 64 disparities and 11 px blocks need 74 columns; StereoBM leaves such an output unwritten.
  const SyntheticPair pair = MakePair(70, 30, 5);
  const BlockMatchOptions options{64, 11, 10, 10};
  ASSERT_TRUE(internal::BlockMatchKernelCovers(options, pair.left.size()));
  const cv::Mat d = MatchBlocks(pair.left, pair.right, options);
  EXPECT_EQ(cv::countNonZero(d != -16), 0);
}

}  // namespace
}  // namespace uavrecon::dense
