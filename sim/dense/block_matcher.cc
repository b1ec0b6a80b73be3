#include "sim/dense/block_matcher.h"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "base/check.h"
#include "base/cpu_features.h"
#include "sim/dense/block_matcher_kernels.h"

namespace uavrecon::dense {
namespace internal {
namespace {

constexpr int kPrefilterCap = 31;  // StereoBM's default preFilterCap

cv::Mat MatchWithOpenCv(const cv::Mat& left, const cv::Mat& right, const BlockMatchOptions& options) {
  cv::Ptr<cv::StereoBM> matcher = cv::StereoBM::create(options.num_disparities, options.block_size_px);
  matcher->setMinDisparity(0);
  matcher->setUniquenessRatio(options.uniqueness_ratio_percent);
  matcher->setTextureThreshold(options.texture_threshold);
  matcher->setSpeckleWindowSize(0);
  matcher->setDisp12MaxDiff(-1);
  cv::Mat disparity;
  matcher->compute(left, right, disparity);
  return disparity;
}

cv::Mat MatchWithAvx2(const cv::Mat& left, const cv::Mat& right, const BlockMatchOptions& options) {
  const int width = left.cols, height = left.rows;
  cv::Mat disparity(left.size(), CV_16SC1);
  // Every byte is written by the prefilter: no zero fill (0.6 MB a pair).
  const auto filtered = std::make_unique_for_overwrite<uint8_t[]>(2 * static_cast<size_t>(width) * height);
  const size_t band_rows = static_cast<size_t>(kBlockMatchBandRows + options.block_size_px);
  std::vector<uint16_t> column_sums(band_rows * options.num_disparities);
  std::vector<int32_t> texture_sums(band_rows);
  BlockMatchJob job;
  job.left = left.data;
  job.right = right.data;
  job.left_step = static_cast<ptrdiff_t>(left.step[0]);
  job.right_step = static_cast<ptrdiff_t>(right.step[0]);
  job.width = width;
  job.height = height;
  job.num_disparities = options.num_disparities;
  job.block_size = options.block_size_px;
  job.uniqueness_ratio_percent = options.uniqueness_ratio_percent;
  job.texture_threshold = options.texture_threshold;
  job.prefilter_cap = kPrefilterCap;
  job.filtered_left = filtered.get();
  job.filtered_right = filtered.get() + static_cast<size_t>(width) * height;
  job.column_sums = column_sums.data();
  job.texture_sums = texture_sums.data();
  job.disparity = disparity.ptr<int16_t>();
  job.disparity_step = static_cast<ptrdiff_t>(disparity.step[0] / sizeof(int16_t));
  UAVRECON_CHECK(MatchBlocksAvx2(job));
  return disparity;
}

}  // namespace

bool BlockMatchKernelCovers(const BlockMatchOptions& options, cv::Size size) {
  // StereoBM's 16-bit path (useShorts: cap <= 31, block <= 21) bounds a window's sum by
  // 21 * 21 * 62 = 27342; with a ratio up to 100% the uniqueness threshold stays below 2^16.
  const bool disparities = options.num_disparities == 16 || options.num_disparities == 32 ||
                           options.num_disparities == 48 || options.num_disparities == 64;
  return disparities && options.block_size_px >= 5 && options.block_size_px <= 21 &&
         options.block_size_px % 2 == 1 && options.uniqueness_ratio_percent >= 0 &&
         options.uniqueness_ratio_percent <= 100 && options.texture_threshold >= 0 &&
         options.block_size_px < std::min(size.width, size.height);  // else StereoBM throws
}

cv::Mat MatchBlocksWith(const cv::Mat& left, const cv::Mat& right, const BlockMatchOptions& options,
                        BlockMatchKernel kernel) {
  if (kernel == BlockMatchKernel::kOpenCv) return MatchWithOpenCv(left, right, options);
  UAVRECON_CHECK(base::CpuHasAvx2());
  UAVRECON_CHECK(BlockMatchKernelCovers(options, left.size()));
  UAVRECON_CHECK(left.type() == CV_8UC1 && right.type() == CV_8UC1 && left.size() == right.size());
  return MatchWithAvx2(left, right, options);
}

}  // namespace internal

cv::Mat MatchBlocks(const cv::Mat& left, const cv::Mat& right, const BlockMatchOptions& options) {
  const bool ours = base::CpuHasAvx2() && left.type() == CV_8UC1 && right.type() == CV_8UC1 &&
                    left.size() == right.size() && internal::BlockMatchKernelCovers(options, left.size());
  return internal::MatchBlocksWith(left, right, options,
                                   ours ? internal::BlockMatchKernel::kAvx2 : internal::BlockMatchKernel::kOpenCv);
}

}  // namespace uavrecon::dense
