#include "sim/slam/descriptor_blur.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "base/check.h"
#include "base/cpu_features.h"
#include "sim/slam/descriptor_blur_kernels.h"
#include "sim/slam/descriptor_blur_lanes.h"

namespace uavrecon::slam {

namespace internal {

bool BlurImageScalar(const uint8_t* src, ptrdiff_t src_step, int width, int height, const ColumnSpan* out_spans,
                     const ColumnSpan* sum_spans, int16_t* rows, uint8_t* dst, ptrdiff_t dst_step) {
  BlurImageLanes<NoLanes>(src, src_step, width, height, out_spans, sum_spans, rows, dst, dst_step);
  return true;
}

bool BlurImageSse2(const uint8_t* src, ptrdiff_t src_step, int width, int height, const ColumnSpan* out_spans,
                   const ColumnSpan* sum_spans, int16_t* rows, uint8_t* dst, ptrdiff_t dst_step) {
#if defined(__SSE2__)
  BlurImageLanes<Sse2Words>(src, src_step, width, height, out_spans, sum_spans, rows, dst, dst_step);
#else
  BlurImageLanes<NoLanes>(src, src_step, width, height, out_spans, sum_spans, rows, dst, dst_step);
#endif
  return true;
}

std::vector<ColumnSpan> BlurSumSpans(std::span<const ColumnSpan> spans, int height) {
  UAVRECON_CHECK(static_cast<int>(spans.size()) == height && height > kBlurRadius);
  // Hulls start empty as {INT_MAX, INT_MIN}, so that min and max grow them without a branch.
  constexpr ColumnSpan kNone{std::numeric_limits<int>::max(), std::numeric_limits<int>::min()};
  std::vector<ColumnSpan> sums(height, kNone);
  for (int y = 0; y < height; ++y) {
    const ColumnSpan& out = spans[y];
    if (out.begin >= out.end) continue;
    for (int j = -kBlurRadius; j <= kBlurRadius; ++j) {
      const int source = y + j < 0 || y + j >= height ? Reflect101(y + j, height) : y + j;
      ColumnSpan& sum = sums[source];
      sum.begin = std::min(sum.begin, out.begin);
      sum.end = std::max(sum.end, out.end);
    }
  }
  for (ColumnSpan& sum : sums) {
    if (sum.begin >= sum.end) sum = ColumnSpan{0, 0};
  }
  return sums;
}

cv::Mat BlurForDescriptorsWith(const cv::Mat& level, std::span<const ColumnSpan> spans, BlurKernel kernel) {
  UAVRECON_CHECK(static_cast<int>(spans.size()) == level.rows);
  for (const ColumnSpan& span : spans) {
    UAVRECON_CHECK(span.begin >= span.end || (span.begin >= 0 && span.end <= level.cols));
  }
  cv::Mat out;
  if (level.type() != CV_8UC1 || level.isSubmatrix() || level.cols < kDescriptorBlurMinSide ||
      level.rows < kDescriptorBlurMinSide) {
    cv::GaussianBlur(level, out, cv::Size(7, 7), 2, 2, cv::BORDER_REFLECT_101);
    return out;
  }
  out.create(level.size(), CV_8UC1);
  const std::vector<ColumnSpan> sum_spans = BlurSumSpans(spans, level.rows);
  std::vector<int16_t> rows(static_cast<size_t>(kDescriptorBlurRingRows) * level.cols);
  const auto src_step = static_cast<ptrdiff_t>(level.step[0]);
  const auto dst_step = static_cast<ptrdiff_t>(out.step[0]);
  switch (kernel) {
    case BlurKernel::kScalar:
      BlurImageScalar(level.data, src_step, level.cols, level.rows, spans.data(), sum_spans.data(), rows.data(),
                      out.data, dst_step);
      break;
    case BlurKernel::kSse2:
      BlurImageSse2(level.data, src_step, level.cols, level.rows, spans.data(), sum_spans.data(), rows.data(),
                    out.data, dst_step);
      break;
    case BlurKernel::kAvx2:
      UAVRECON_CHECK(base::CpuHasAvx2());
      UAVRECON_CHECK(BlurImageAvx2(level.data, src_step, level.cols, level.rows, spans.data(), sum_spans.data(),
                                   rows.data(), out.data, dst_step));
      break;
  }
  return out;
}

cv::Mat BlurForDescriptorsWith(const cv::Mat& level, BlurKernel kernel) {
  const std::vector<ColumnSpan> whole(std::max(level.rows, 0), ColumnSpan{0, level.cols});
  return BlurForDescriptorsWith(level, whole, kernel);
}

}  // namespace internal

namespace {
internal::BlurKernel FastestKernel() {
  return base::CpuHasAvx2() ? internal::BlurKernel::kAvx2 : internal::BlurKernel::kSse2;
}
}  // namespace

cv::Mat BlurForDescriptors(const cv::Mat& level) { return internal::BlurForDescriptorsWith(level, FastestKernel()); }

cv::Mat BlurForDescriptors(const cv::Mat& level, std::span<const ColumnSpan> spans) {
  return internal::BlurForDescriptorsWith(level, spans, FastestKernel());
}

}  // namespace uavrecon::slam
