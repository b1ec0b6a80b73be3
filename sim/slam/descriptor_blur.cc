#include "sim/slam/descriptor_blur.h"

#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "base/check.h"
#include "base/cpu_features.h"
#include "sim/slam/descriptor_blur_kernels.h"
#include "sim/slam/descriptor_blur_lanes.h"

namespace uavrecon::slam {

namespace internal {

bool BlurImageScalar(const uint8_t* src, ptrdiff_t src_step, int width, int height, int16_t* rows,
                     uint8_t* dst, ptrdiff_t dst_step) {
  BlurImageLanes<NoLanes>(src, src_step, width, height, rows, dst, dst_step);
  return true;
}

bool BlurImageSse2(const uint8_t* src, ptrdiff_t src_step, int width, int height, int16_t* rows,
                   uint8_t* dst, ptrdiff_t dst_step) {
#if defined(__SSE2__)
  BlurImageLanes<Sse2Words>(src, src_step, width, height, rows, dst, dst_step);
#else
  BlurImageLanes<NoLanes>(src, src_step, width, height, rows, dst, dst_step);
#endif
  return true;
}

cv::Mat BlurForDescriptorsWith(const cv::Mat& level, BlurKernel kernel) {
  cv::Mat out;
  if (level.type() != CV_8UC1 || level.isSubmatrix() || level.cols < kDescriptorBlurMinSide ||
      level.rows < kDescriptorBlurMinSide) {
    cv::GaussianBlur(level, out, cv::Size(7, 7), 2, 2, cv::BORDER_REFLECT_101);
    return out;
  }
  out.create(level.size(), CV_8UC1);
  std::vector<int16_t> rows(static_cast<size_t>(kDescriptorBlurRingRows) * level.cols);
  const auto src_step = static_cast<ptrdiff_t>(level.step[0]);
  const auto dst_step = static_cast<ptrdiff_t>(out.step[0]);
  switch (kernel) {
    case BlurKernel::kScalar:
      BlurImageScalar(level.data, src_step, level.cols, level.rows, rows.data(), out.data, dst_step);
      break;
    case BlurKernel::kSse2:
      BlurImageSse2(level.data, src_step, level.cols, level.rows, rows.data(), out.data, dst_step);
      break;
    case BlurKernel::kAvx2:
      UAVRECON_CHECK(base::CpuHasAvx2());
      UAVRECON_CHECK(BlurImageAvx2(level.data, src_step, level.cols, level.rows, rows.data(), out.data, dst_step));
      break;
  }
  return out;
}

}  // namespace internal

cv::Mat BlurForDescriptors(const cv::Mat& level) {
  return internal::BlurForDescriptorsWith(level, base::CpuHasAvx2() ? internal::BlurKernel::kAvx2
                                                                    : internal::BlurKernel::kSse2);
}

}  // namespace uavrecon::slam
