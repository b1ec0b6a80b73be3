// DescriptorBlur's kernel in AVX2's sixteen 16-bit lanes (descriptor_blur_lanes.h). This file
// alone is built with -mavx2 (sim/slam/CMakeLists.txt), and BlurForDescriptors calls it only
// when the CPU has AVX2. It includes nothing with inline code of its own: see the lanes header.
#include "sim/slam/descriptor_blur_kernels.h"
#include "sim/slam/descriptor_blur_lanes.h"

namespace uavrecon::slam::internal {

bool BlurImageAvx2(const uint8_t* src, ptrdiff_t src_step, int width, int height, const ColumnSpan* out_spans,
                   const ColumnSpan* sum_spans, int16_t* rows, uint8_t* dst, ptrdiff_t dst_step) {
#if defined(__AVX2__)
  BlurImageLanes<Avx2Words>(src, src_step, width, height, out_spans, sum_spans, rows, dst, dst_step);
  return true;
#else
  (void)src, (void)src_step, (void)width, (void)height, (void)out_spans, (void)sum_spans, (void)rows, (void)dst,
      (void)dst_step;
  return false;
#endif
}

}  // namespace uavrecon::slam::internal
