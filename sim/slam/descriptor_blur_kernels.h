// DescriptorBlur's kernels (descriptor_blur.h), declared in a header with no inline code so
// that the file built for AVX2 (descriptor_blur_avx2.cc) can include it.
//
// Each smooths the CV_8UC1 image of `width` x `height` pixels (both at least
// kDescriptorBlurMinSide) at `src` (rows `src_step` bytes apart) into `dst` (`dst_step`) as
// OpenCV's fixed-point GaussianBlur(7x7, sigma 2, BORDER_REFLECT_101) does, bit for bit, at
// the pixels of `out_spans` (one per row, inside [0, width)); other pixels of `dst` may be
// written with anything. `sum_spans` (one per row) says which columns of each source row's
// horizontal sums to make: for every row s, at least the hull of out_spans[y] over the output
// rows y whose 7 (reflected) source rows include s (BlurSumSpans makes exactly that).
// `rows` is scratch for kDescriptorBlurRingRows rows of `width` int16 values. The AVX2 kernel
// requires base::CpuHasAvx2(); a kernel the build cannot make does nothing and returns false
// (the others return true).
#ifndef UAVRECON_SIM_SLAM_DESCRIPTOR_BLUR_KERNELS_H_
#define UAVRECON_SIM_SLAM_DESCRIPTOR_BLUR_KERNELS_H_

#include <stddef.h>
#include <stdint.h>

namespace uavrecon::slam {

// The columns [begin, end) of one image row; empty when begin >= end. (A plain aggregate: no
// inline code, see above.)
struct ColumnSpan {
  int begin;
  int end;
};

namespace internal {

constexpr int kDescriptorBlurMinSide = 8;
constexpr int kDescriptorBlurRingRows = 8;

bool BlurImageScalar(const uint8_t* src, ptrdiff_t src_step, int width, int height, const ColumnSpan* out_spans,
                     const ColumnSpan* sum_spans, int16_t* rows, uint8_t* dst, ptrdiff_t dst_step);
bool BlurImageSse2(const uint8_t* src, ptrdiff_t src_step, int width, int height, const ColumnSpan* out_spans,
                   const ColumnSpan* sum_spans, int16_t* rows, uint8_t* dst, ptrdiff_t dst_step);
bool BlurImageAvx2(const uint8_t* src, ptrdiff_t src_step, int width, int height, const ColumnSpan* out_spans,
                   const ColumnSpan* sum_spans, int16_t* rows, uint8_t* dst, ptrdiff_t dst_step);

}  // namespace internal
}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_DESCRIPTOR_BLUR_KERNELS_H_
