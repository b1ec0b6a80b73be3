#include "sim/dense/stereo_depth.h"

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <opencv2/imgproc.hpp>

#include "absl/strings/str_cat.h"
#include "sim/dense/block_matcher.h"
#include "sim/dense/speckle_filter.h"

namespace uavrecon::dense {
namespace {

constexpr int kDisparityScale = 16;  // StereoBM's CV_16S output: 4 fractional bits
constexpr int16_t kNoDisparity = -kDisparityScale;  // what StereoBM writes where it found none

absl::Status OutOfRange(const char* field, double value, const char* rule) {
  return absl::InvalidArgumentError(
      absl::StrCat("dense stereo: ", field, " = ", value, " must be ", rule));
}

BlockMatchOptions MatcherOptions(const StereoDepthOptions& options) {
  return BlockMatchOptions{options.num_disparities, options.block_size_px, options.uniqueness_ratio_percent,
                           options.texture_threshold};
}

// Drops left disparities the right image's own match does not confirm: the right pixel a left
// pixel matched must match back within `max_difference_px` (the mirrored pair gives the
// right image's disparities with the same matcher).
void CheckLeftRight(const cv::Mat& right_disparity, double max_difference_px, cv::Mat* left_disparity) {
  const double max_difference = max_difference_px * kDisparityScale;
  for (int y = 0; y < left_disparity->rows; ++y) {
    int16_t* left_row = left_disparity->ptr<int16_t>(y);
    const int16_t* right_row = right_disparity.ptr<int16_t>(y);
    for (int x = 0; x < left_disparity->cols; ++x) {
      const int d = left_row[x];
      if (d <= 0) continue;
      const int xr = x - static_cast<int>(std::lround(static_cast<double>(d) / kDisparityScale));
      if (xr < 0 || right_row[xr] <= 0 || std::abs(right_row[xr] - d) > max_difference) {
        left_row[x] = kNoDisparity;
      }
    }
  }
}

// Whether disparity d has no value or a 4-neighbour n (with a value) more than one pixel off.
inline bool IsEdge(int d, int left, int right, int up, int down) {
  if (d <= 0) return true;
  for (int n : {left, right, up, down}) {
    if (n > 0 && std::abs(n - d) > kDisparityScale) return true;
  }
  return false;
}

#if defined(__SSE2__)
// IsEdge for 8 pixels from x on (16-bit lanes; disparities are in [-16, 1024), so the
// differences fit).
inline __m128i EdgeLanes(const int16_t* row, const int16_t* up, const int16_t* down, int x) {
  auto load = [](const int16_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); };
  const __m128i d = load(row + x), zero = _mm_setzero_si128(), step = _mm_set1_epi16(kDisparityScale);
  __m128i edge = _mm_cmpgt_epi16(_mm_set1_epi16(1), d);  // d <= 0
  for (const __m128i n : {load(row + x - 1), load(row + x + 1), load(up + x), load(down + x)}) {
    const __m128i far = _mm_or_si128(_mm_cmpgt_epi16(_mm_sub_epi16(n, d), step), _mm_cmpgt_epi16(_mm_sub_epi16(d, n), step));
    edge = _mm_or_si128(edge, _mm_and_si128(_mm_cmpgt_epi16(n, zero), far));
  }
  return edge;
}
#endif

// The pixels IsEdge marks (1, else 0); the rows beyond the first and last count as copies of
// them, as do the columns.
cv::Mat MarkEdges(const cv::Mat& disparity) {
  cv::Mat edge(disparity.size(), CV_8UC1);
  const int width = disparity.cols;
  for (int y = 0; y < disparity.rows; ++y) {
    const int16_t* row = disparity.ptr<int16_t>(y);
    const int16_t* up = disparity.ptr<int16_t>(std::max(y - 1, 0));
    const int16_t* down = disparity.ptr<int16_t>(std::min(y + 1, disparity.rows - 1));
    uint8_t* e = edge.ptr<uint8_t>(y);
    auto mark = [&](int x) {
      e[x] = IsEdge(row[x], row[std::max(x - 1, 0)], row[std::min(x + 1, width - 1)], up[x], down[x]) ? 1 : 0;
    };
    mark(0);
    int x = 1;
#if defined(__SSE2__)
    for (; x + 8 < width; x += 8) {
      const __m128i lanes = EdgeLanes(row, up, down, x);
      _mm_storel_epi64(reinterpret_cast<__m128i*>(e + x), _mm_and_si128(_mm_packs_epi16(lanes, lanes), _mm_set1_epi8(1)));
    }
#endif
    for (; x < width; ++x) mark(x);
  }
  return edge;
}

// Drops disparities within `margin_px` of a pixel without one or of a step of more than one
// pixel to a 4-neighbour (a silhouette: the nearer surface is smeared across it).
void DropNearEdges(int margin_px, cv::Mat* disparity) {
  cv::Mat edge = MarkEdges(*disparity);
  cv::dilate(edge, edge, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * margin_px + 1, 2 * margin_px + 1)));
  disparity->setTo(kNoDisparity, edge);
}

// z = f b / d for each positive disparity d (in StereoBM's 1/16 px), 0 where outside
// [min_depth_m, max_depth_m] or d <= 0: a table over every value StereoBM gives (below
// num_disparities * 16), filled with the division the depth of each pixel used to take, so
// it is the same float.
cv::Mat DepthFromDisparity(const cv::Mat& disparity, const geometry::StereoCameraModel& camera,
                           const StereoDepthOptions& options) {
  const double bf_scaled = camera.bf() * kDisparityScale;
  auto depth_of_value = [&](int d) {
    const double depth_m = bf_scaled / d;
    return depth_m >= options.min_depth_m && depth_m <= options.max_depth_m ? static_cast<float>(depth_m) : 0.0f;
  };
  const int values = options.num_disparities * kDisparityScale;
  std::vector<float> depth_of(values, 0.0f);
  for (int d = 1; d < values; ++d) depth_of[d] = depth_of_value(d);
  cv::Mat depth(disparity.size(), CV_32FC1);
  for (int y = 0; y < disparity.rows; ++y) {
    const int16_t* d = disparity.ptr<int16_t>(y);
    float* z = depth.ptr<float>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      const int v = std::max<int>(d[x], 0);
      z[x] = v < values ? depth_of[v] : depth_of_value(v);
    }
  }
  return depth;
}

}  // namespace

absl::Status ValidateStereoDepthOptions(const StereoDepthOptions& o) {
  if (o.num_disparities <= 0 || o.num_disparities % 16 != 0 || o.num_disparities > 256) {
    return OutOfRange("num_disparities", o.num_disparities, "a multiple of 16 in [16, 256]");
  }
  if (o.block_size_px < 5 || o.block_size_px > 31 || o.block_size_px % 2 == 0) {
    return OutOfRange("block_size_px", o.block_size_px, "odd, in [5, 31]");
  }
  if (o.uniqueness_ratio_percent < 0 || o.uniqueness_ratio_percent > 100) {
    return OutOfRange("uniqueness_ratio_percent", o.uniqueness_ratio_percent, "in [0, 100]");
  }
  if (o.texture_threshold < 0) return OutOfRange("texture_threshold", o.texture_threshold, ">= 0");
  if (!std::isfinite(o.max_left_right_difference_px)) {
    return OutOfRange("max_left_right_difference_px", o.max_left_right_difference_px, "finite");
  }
  if (o.speckle_window_px < 0) return OutOfRange("speckle_window_px", o.speckle_window_px, ">= 0");
  if (o.speckle_range_px < 1) return OutOfRange("speckle_range_px", o.speckle_range_px, ">= 1");
  if (o.edge_margin_px < 0 || o.edge_margin_px > 32) {
    return OutOfRange("edge_margin_px", o.edge_margin_px, "in [0, 32]");
  }
  if (!(o.min_depth_m > 0) || !std::isfinite(o.min_depth_m)) {
    return OutOfRange("min_depth_m", o.min_depth_m, "positive and finite");
  }
  if (!(o.max_depth_m > o.min_depth_m) || !std::isfinite(o.max_depth_m)) {
    return OutOfRange("max_depth_m", o.max_depth_m, "finite and above min_depth_m");
  }
  return absl::OkStatus();
}

absl::StatusOr<cv::Mat> DepthFromStereo(const cv::Mat& left, const cv::Mat& right,
                                        const geometry::StereoCameraModel& camera,
                                        const StereoDepthOptions& options) {
  if (absl::Status s = ValidateStereoDepthOptions(options); !s.ok()) return s;
  for (const cv::Mat* image : {&left, &right}) {
    if (image->type() != CV_8UC1 || image->cols != camera.width_px || image->rows != camera.height_px) {
      return absl::InvalidArgumentError(absl::StrCat(
          "dense stereo: images must be CV_8UC1 of the camera's ", camera.width_px, "x",
          camera.height_px, " px, got type ", image->type(), " of ", image->cols, "x", image->rows));
    }
  }
  if (options.block_size_px >= std::min(camera.width_px, camera.height_px)) {  // StereoBM would throw
    return absl::InvalidArgumentError(absl::StrCat("dense stereo: block_size_px = ", options.block_size_px,
                                                   " must be smaller than the images' ", camera.width_px, "x",
                                                   camera.height_px, " px"));
  }
  if (!(camera.fx_px > 0) || !(camera.baseline_m > 0)) {
    return absl::InvalidArgumentError(absl::StrCat("dense stereo: camera fx_px = ", camera.fx_px,
                                                   " and baseline_m = ", camera.baseline_m,
                                                   " must be positive"));
  }
  const BlockMatchOptions matcher = MatcherOptions(options);
  cv::Mat disparity = MatchBlocks(left, right, matcher);
  if (options.max_left_right_difference_px >= 0) {
    cv::Mat left_mirrored, right_mirrored, right_disparity;
    cv::flip(left, left_mirrored, 1);
    cv::flip(right, right_mirrored, 1);
    const cv::Mat right_disparity_mirrored = MatchBlocks(right_mirrored, left_mirrored, matcher);
    cv::flip(right_disparity_mirrored, right_disparity, 1);
    CheckLeftRight(right_disparity, options.max_left_right_difference_px, &disparity);
  }
  if (options.speckle_window_px > 0) {
    FilterSpeckles(kNoDisparity, options.speckle_window_px, options.speckle_range_px * kDisparityScale, &disparity);
  }
  if (options.edge_margin_px > 0) DropNearEdges(options.edge_margin_px, &disparity);
  return DepthFromDisparity(disparity, camera, options);
}

}  // namespace uavrecon::dense
