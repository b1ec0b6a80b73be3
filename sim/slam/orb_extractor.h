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

#include "sim/slam/intensity_centroid.h"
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

// One image's extraction in parts (OrbExtractor::BeginExtraction): the pyramid is built, and
// each level's keypoints and descriptors fill their own slot.
struct OrbExtraction {
  OrbFeatures features;  // pyramid and ratios; keypoints and descriptors come with Finish
  std::vector<std::vector<cv::KeyPoint>> level_keypoints;
  std::vector<std::vector<Descriptor>> level_descriptors;
};

// Deterministic: the same image gives the same features, bit for bit. Const methods are
// thread-safe (no mutable state).
class OrbExtractor {
 public:
  explicit OrbExtractor(const OrbExtractorOptions& options);

  // `image` is CV_8UC1. Returns at most about `num_features` keypoints.
  OrbFeatures Extract(const cv::Mat& image) const;

  // Extract in parts, so that two threads can share one image (levels are independent once
  // the pyramid is built; ORB-SLAM2 spreads and describes each level on its own):
  // BeginExtraction builds the pyramid of `image` (CV_8UC1, which must stay unchanged until
  // Finish: level 0 is the image itself); ExtractLevel then extracts level `level` in
  // [0, pyramid_levels), each level exactly once, in any order and from any thread (calls for
  // different levels write different slots and may run at the same time); FinishExtraction
  // concatenates the levels in order. The result is Extract's, bit for bit.
  OrbExtraction BeginExtraction(const cv::Mat& image) const;
  // BeginExtraction in two parts, so that level 0 can be extracted while the pyramid is
  // built: StartExtraction sizes the slots and sets level 0 (the image) and every level's
  // ratio; BuildPyramid then makes levels 1 and up. ExtractLevel(0) may run between them or
  // at the same time as BuildPyramid (it reads level 0 and the ratios alone, which
  // BuildPyramid leaves as they are); the other levels only after BuildPyramid.
  // BeginExtraction is StartExtraction then BuildPyramid.
  OrbExtraction StartExtraction(const cv::Mat& image) const;
  void BuildPyramid(OrbExtraction* extraction) const;
  void ExtractLevel(int level, OrbExtraction* extraction) const;
  OrbFeatures FinishExtraction(OrbExtraction extraction) const;

  const PyramidScales& scales() const { return scales_; }
  const OrbExtractorOptions& options() const { return options_; }

 private:
  // The size of pyramid level `level` of an image of `image_size`.
  cv::Size LevelSize(const cv::Size& image_size, int level) const;
  // FAST corners of one level inside the edge margin: the initial threshold over the level,
  // the low one in fallback cells where it found none.
  std::vector<cv::KeyPoint> DetectCorners(const cv::Mat& level) const;
  // At most `wanted` of `candidates`, round-robin over distribution cells, strongest first.
  std::vector<cv::KeyPoint> SpreadEvenly(const cv::Mat& level, const std::vector<cv::KeyPoint>& candidates,
                                         int wanted) const;
  // Orientation and steered BRIEF of `kept` on level `l`, appended in level-0 coordinates.
  void Describe(int l, const cv::Mat& level, const std::vector<cv::KeyPoint>& kept, double ratio_x, double ratio_y,
                std::vector<cv::KeyPoint>* keypoints, std::vector<Descriptor>* descriptors) const;

  OrbExtractorOptions options_;
  PyramidScales scales_;
  std::vector<int> features_per_level_;
  // 256 point pairs (x1, y1, x2, y2) of the BRIEF test pattern.
  std::vector<std::array<int8_t, 4>> pattern_;
  // pattern_ rotated by 0..359 degrees: 360 x 256 entries.
  std::vector<std::array<int8_t, 4>> rotated_patterns_;
  IntensityCentroid centroid_;  // the orientation's moments
};

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_ORB_EXTRACTOR_H_
