// The smoothing of each pyramid level before its BRIEF descriptors are taken (ORB-SLAM2's
// ORBextractor: GaussianBlur, 7x7, sigma 2, BORDER_REFLECT_101; Rublee et al., ICCV 2011,
// section 4.1, smooth the patch so single-pixel noise does not flip the binary tests).
//
// It gives cv::GaussianBlur's bits exactly, in about a third of its time (slam_bench
// BM_BlurPyramid, the 8 levels of a 640x480 image: OpenCV 1.27 ms, ours 0.66 ms with SSE2,
// 0.45 ms with AVX2; docs/slam.md): OpenCV's fixed-point arithmetic is exact integer
// arithmetic, so our own vector form (descriptor_blur_lanes.h) reproduces it.
#ifndef UAVRECON_SIM_SLAM_DESCRIPTOR_BLUR_H_
#define UAVRECON_SIM_SLAM_DESCRIPTOR_BLUR_H_

#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/slam/descriptor_blur_kernels.h"

namespace uavrecon::slam {

// Equals cv::GaussianBlur(level, out, cv::Size(7, 7), 2, 2, cv::BORDER_REFLECT_101) for every
// `level`. A CV_8UC1 level that is not a submatrix (where OpenCV takes its fixed-point path)
// and is at least 8 x 8 takes our kernels (AVX2 when base::CpuHasAvx2(), else SSE2); any other
// goes to OpenCV. Thread-safe.
cv::Mat BlurForDescriptors(const cv::Mat& level);

// The same bytes at the pixels of `spans` only: spans[y] are the columns wanted in row y
// (spans.size() == level.rows, each span inside [0, level.cols) or empty). The other pixels
// of the result are unspecified. The ORB extractor's descriptors read only the patches
// around their keypoints: 45% of the levels' pixels in the reference mission, 59% as each
// row's hull (docs/slam.md).
cv::Mat BlurForDescriptors(const cv::Mat& level, std::span<const ColumnSpan> spans);

namespace internal {
// Which kernel BlurForDescriptors uses for the fast path; for tests.
enum class BlurKernel { kScalar, kSse2, kAvx2 };
// BlurForDescriptors with a chosen kernel. kAvx2 requires base::CpuHasAvx2().
cv::Mat BlurForDescriptorsWith(const cv::Mat& level, BlurKernel kernel);
cv::Mat BlurForDescriptorsWith(const cv::Mat& level, std::span<const ColumnSpan> spans, BlurKernel kernel);
// The source rows' columns the kernels must sum for the output `spans` of an image of
// `height` rows (descriptor_blur_kernels.h).
std::vector<ColumnSpan> BlurSumSpans(std::span<const ColumnSpan> spans, int height);
}  // namespace internal

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_DESCRIPTOR_BLUR_H_
