// DescriptorBlur's whole-image kernels (descriptor_blur.h), declared in a header with no
// inline code so that the file built for AVX2 (descriptor_blur_avx2.cc) can include it.
//
// Each smooths the CV_8UC1 image of `width` x `height` pixels (both at least
// kDescriptorBlurMinSide) at `src` (rows `src_step` bytes apart) into `dst` (`dst_step`) as
// OpenCV's fixed-point GaussianBlur(7x7, sigma 2, BORDER_REFLECT_101) does, bit for bit.
// `rows` is scratch for kDescriptorBlurRingRows rows of `width` int16 values. The AVX2 kernel
// requires base::CpuHasAvx2(); a kernel the build cannot make does nothing and returns false
// (the others return true).
#ifndef UAVRECON_SIM_SLAM_DESCRIPTOR_BLUR_KERNELS_H_
#define UAVRECON_SIM_SLAM_DESCRIPTOR_BLUR_KERNELS_H_

#include <stddef.h>
#include <stdint.h>

namespace uavrecon::slam::internal {

constexpr int kDescriptorBlurMinSide = 8;
constexpr int kDescriptorBlurRingRows = 8;

bool BlurImageScalar(const uint8_t* src, ptrdiff_t src_step, int width, int height, int16_t* rows,
                     uint8_t* dst, ptrdiff_t dst_step);
bool BlurImageSse2(const uint8_t* src, ptrdiff_t src_step, int width, int height, int16_t* rows,
                   uint8_t* dst, ptrdiff_t dst_step);
bool BlurImageAvx2(const uint8_t* src, ptrdiff_t src_step, int width, int height, int16_t* rows,
                   uint8_t* dst, ptrdiff_t dst_step);

}  // namespace uavrecon::slam::internal

#endif  // UAVRECON_SIM_SLAM_DESCRIPTOR_BLUR_KERNELS_H_
