// The block matcher's whole-image kernel (block_matcher.h), declared in a header with no inline
// code so that the file built for AVX2 (block_matcher_avx2.cc) can include it.
#ifndef UAVRECON_SIM_DENSE_BLOCK_MATCHER_KERNELS_H_
#define UAVRECON_SIM_DENSE_BLOCK_MATCHER_KERNELS_H_

#include <stddef.h>
#include <stdint.h>

namespace uavrecon::dense::internal {

// StereoBM's value where it gives no disparity ((minDisparity - 1) << 4, minDisparity 0).
constexpr int16_t kBlockMatchFiltered = -16;
// Output rows matched per pass: the pass's column sums (rows + block) x disparities x 2 bytes
// stay in the first-level cache (about 16 KiB at 64 disparities and 11 px blocks).
constexpr int kBlockMatchBandRows = 120;

// One matching job. The caller (block_matcher.cc) has checked that the job is in the kernel's
// domain (BlockMatchKernelCovers) and sized the scratch buffers.
struct BlockMatchJob {
  const uint8_t* left = nullptr;   // rectified CV_8UC1 images, rows `*_step` bytes apart
  const uint8_t* right = nullptr;
  ptrdiff_t left_step = 0;
  ptrdiff_t right_step = 0;
  int width = 0;
  int height = 0;
  int num_disparities = 0;        // 16, 32, 48 or 64
  int block_size = 0;             // odd, 5..21
  int uniqueness_ratio_percent = 0;
  int texture_threshold = 0;
  int prefilter_cap = 31;         // StereoBM's preFilterCap, 1..31
  uint8_t* filtered_left = nullptr;   // scratch: width x height, rows `width` bytes apart
  uint8_t* filtered_right = nullptr;  // the same
  uint16_t* column_sums = nullptr;    // scratch: (kBlockMatchBandRows + block_size) x num_disparities
  int32_t* texture_sums = nullptr;    // scratch: kBlockMatchBandRows + block_size
  int16_t* disparity = nullptr;       // out: width x height, rows `disparity_step` elements apart
  ptrdiff_t disparity_step = 0;
};

// Fills job.disparity with what cv::StereoBM (XSOBEL prefilter, minDisparity 0, no
// left-right check, no speckle filter, CV_16S output) computes for the pair, bit for bit.
// Requires base::CpuHasAvx2(); returns false, doing nothing, in a build without AVX2.
bool MatchBlocksAvx2(const BlockMatchJob& job);

}  // namespace uavrecon::dense::internal

#endif  // UAVRECON_SIM_DENSE_BLOCK_MATCHER_KERNELS_H_
