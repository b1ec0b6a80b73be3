// ORB features over an image pyramid, spread evenly over the image (ORB-SLAM2 III-A, ORB-SLAM
// section III / IV-A): FAST corners per level, detected with an initial threshold and, in grid
// cells where it finds nothing, again with a lower threshold; the strongest corners are kept
// per distribution cell so every part of the image contributes; orientation by the intensity
// centroid; a steered BRIEF (rBRIEF) descriptor of 256 bits on the Gaussian-smoothed level.
#ifndef UAVRECON_SIM_SLAM_ORB_EXTRACTOR_H_
#define UAVRECON_SIM_SLAM_ORB_EXTRACTOR_H_

#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/slam/types.h"

namespace uavrecon::slam {

struct OrbExtractorOptions {
  int num_features = 1000;
  int pyramid_levels = 8;
  double scale_factor = 1.2;
  int fast_threshold_initial = 20;
  int fast_threshold_min = 7;
};

// Keypoints in level-0 pixel coordinates (`pt`), `octave` = pyramid level, `angle` in degrees,
// plus the level images (unsmoothed), which the stereo matcher correlates on.
struct OrbFeatures {
  std::vector<cv::KeyPoint> keypoints;
  std::vector<Descriptor> descriptors;
  std::vector<cv::Mat> pyramid;  // CV_8UC1 per level
  // Exact level-0 / level size ratios: level pixel x maps to level-0 (x + 0.5) * ratio - 0.5.
  std::vector<double> ratio_x, ratio_y;
};

// Deterministic: the same image gives the same features, bit for bit. Const methods are
// thread-safe (no mutable state).
class OrbExtractor {
 public:
  explicit OrbExtractor(const OrbExtractorOptions& options);

  // `image` is CV_8UC1. Returns at most about `num_features` keypoints.
  OrbFeatures Extract(const cv::Mat& image) const;

  const PyramidScales& scales() const { return scales_; }
  const OrbExtractorOptions& options() const { return options_; }

 private:
  OrbExtractorOptions options_;
  PyramidScales scales_;
  std::vector<int> features_per_level_;
  // 256 point pairs (x1, y1, x2, y2) of the BRIEF test pattern.
  std::vector<std::array<int8_t, 4>> pattern_;
  // pattern_ rotated by 0..359 degrees: 360 x 256 entries.
  std::vector<std::array<int8_t, 4>> rotated_patterns_;
  // Half-width of the circular orientation patch per row offset.
  std::vector<int> umax_;
};

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_ORB_EXTRACTOR_H_
