// Block matching for dense stereo depth: what cv::StereoBM computes (Konolige's small-vision
// block matcher: x-Sobel prefilter, sums of absolute differences over square blocks, texture
// and uniqueness tests, parabolic sub-pixel fit), bit for bit, about twice as fast on a CPU
// with AVX2 (dense_bench BM_BlockMatch, docs/dense.md).
//
// StereoBM's arithmetic is exact integer arithmetic, so our kernel (block_matcher_avx2.cc)
// gives its results in another order of work. On a CPU without AVX2, and for options outside
// the kernel's domain, OpenCV's own StereoBM runs: the same bytes on every CPU either way.
#ifndef UAVRECON_SIM_DENSE_BLOCK_MATCHER_H_
#define UAVRECON_SIM_DENSE_BLOCK_MATCHER_H_

#include <opencv2/core.hpp>

namespace uavrecon::dense {

// StereoBM's parameters that DepthFromStereo sets; the others keep StereoBM's defaults
// (XSOBEL prefilter with cap 31, minDisparity 0), and there is no left-right check
// (disp12MaxDiff -1) and no speckle filter.
struct BlockMatchOptions {
  int num_disparities = 64;           // a positive multiple of 16
  int block_size_px = 11;             // odd, >= 5
  int uniqueness_ratio_percent = 10;  // >= 0
  int texture_threshold = 10;         // >= 0
};

// The CV_16S disparity (4 fractional bits; -16 where there is none) of each pixel of `left`,
// equal to cv::StereoBM::compute with `options`. `left` and `right` are CV_8UC1 images of one
// size; options and sizes are the caller's to check, as StereoBM (which throws cv::Exception
// for ones it rejects) would. One exception: where StereoBM's valid region is empty (images
// narrower than num_disparities + block_size - 1 or lower than block_size), StereoBM leaves the
// output unwritten and ours is -16 everywhere.
cv::Mat MatchBlocks(const cv::Mat& left, const cv::Mat& right, const BlockMatchOptions& options);

namespace internal {
enum class BlockMatchKernel { kOpenCv, kAvx2 };
// Whether our kernel computes `options` on images of `size` (else MatchBlocks calls OpenCV):
// up to 64 disparities, blocks up to 21 px (where StereoBM's sums fit 16 bits), uniqueness
// ratios up to 100%, blocks smaller than both sides of the images (StereoBM rejects larger).
bool BlockMatchKernelCovers(const BlockMatchOptions& options, cv::Size size);
// MatchBlocks with a chosen kernel, for tests. kAvx2 requires base::CpuHasAvx2() and
// BlockMatchKernelCovers.
cv::Mat MatchBlocksWith(const cv::Mat& left, const cv::Mat& right, const BlockMatchOptions& options,
                        BlockMatchKernel kernel);
}  // namespace internal

}  // namespace uavrecon::dense

#endif  // UAVRECON_SIM_DENSE_BLOCK_MATCHER_H_
