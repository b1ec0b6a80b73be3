// Dense depth from a rectified stereo pair, for the dense surface model (issue 17): block
// matching on the left image (cv::StereoBM's disparities, block_matcher.h); optionally a
// left-right consistency check against the match of the mirrored pair; the speckle filter
// (cv::filterSpeckles' result, speckle_filter.h); a margin around silhouettes, where block
// matching smears the nearer surface outwards; and depth z = f b / d kept only inside the
// range where stereo depth is trustworthy at this baseline.
//
// StereoBM, not StereoSGBM: on our renders of the reference cylinder BM's depth is the more
// accurate of the two at about a fifth of SGBM's cost (../shared/notes, docs/dense.md). The
// defaults were chosen on rendered pairs against the true depth (docs/dense.md): 11 px blocks
// (7 px: median error 1.2 instead of 0.9 cm), a 5 px edge margin (wrong depths beside
// silhouettes 3-6% -> 0.1-0.6% of the depths given, for 5-8% less coverage), and no
// left-right check (on top of the margin it removed almost nothing and doubles the cost).
// Integer arithmetic (and one double division per disparity value): the same bytes on every
// x86-64 CPU, whether the block matcher runs our AVX2 kernel or StereoBM.
#ifndef UAVRECON_SIM_DENSE_STEREO_DEPTH_H_
#define UAVRECON_SIM_DENSE_STEREO_DEPTH_H_

#include <opencv2/core.hpp>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "sim/geometry/stereo_camera_model.h"

namespace uavrecon::dense {

struct StereoDepthOptions {
  int num_disparities = 64;        // searched disparities [0, n): a positive multiple of 16
  int block_size_px = 11;          // odd, 5..31: side of the matched square
  int uniqueness_ratio_percent = 10;  // the best cost must beat the second best by this
  int texture_threshold = 10;      // blocks with less texture (x-Sobel sum) give no match
  double max_left_right_difference_px = -1;  // < 0: no left-right check
  int speckle_window_px = 100;     // disparity blobs smaller than this are dropped; 0: none
  int speckle_range_px = 1;        // disparity step that still joins a blob, whole pixels
  // Depths closer than this to a pixel without one, or to a disparity step of more than
  // 1 px, are dropped: block matching smears the nearer surface over its silhouette by up
  // to half a block. 0: keep them.
  int edge_margin_px = 5;
  double min_depth_m = 0.5;        // depths outside [min, max] are dropped
  double max_depth_m = 4.4;        // the default: 40 baselines of 0.11 m (ORB-SLAM2's close range)
};

// OK, or INVALID_ARGUMENT naming the first option out of its range.
absl::Status ValidateStereoDepthOptions(const StereoDepthOptions& options);

// Depth in metres (CV_32FC1, the left image's size) of each left-image pixel, 0 where there is
// none. `left` and `right` are rectified CV_8UC1 images of `camera`'s size. INVALID_ARGUMENT
// for images of another type or size, or for invalid options.
absl::StatusOr<cv::Mat> DepthFromStereo(const cv::Mat& left, const cv::Mat& right,
                                        const geometry::StereoCameraModel& camera,
                                        const StereoDepthOptions& options);

}  // namespace uavrecon::dense

#endif  // UAVRECON_SIM_DENSE_STEREO_DEPTH_H_
