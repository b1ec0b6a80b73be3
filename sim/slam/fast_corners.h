// FAST-9 corners (Rosten and Drummond, ECCV 2006; Rosten, Porter and Drummond, PAMI 2010,
// section 2) scored once per pixel, so that one pass over a pyramid level serves both of the
// ORB extractor's thresholds and every one of its fallback cells (ORB-SLAM2 III-A). Calling
// cv::FAST once for the level and again for each of ~500 small cells per image cost 2.8 ms an
// image, most of it in the cells' scalar tails and per-call set-up (docs/mission.md, issue 20).
//
// The corners are cv::FAST's (TYPE_9_16, non-maximum suppression on), bit for bit:
// - a pixel of grey level v is a corner at threshold t when 9 contiguous pixels of the
//   16-pixel Bresenham circle of radius 3 are all brighter than v + t or all darker than v - t;
// - its score is OpenCV's (cornerScore<16>): the largest t at which it is a corner, that is
//   max over the 16 arcs of 9 of max(min(v - x), min(x - v)), less 1;
// - it is kept when its score exceeds that of each of its 8 neighbours that is a corner at t
//   inside the same window (pixels outside the window count as 0, as in cv::FAST).
// Since a kept corner scores >= t, a neighbour scoring below t can never beat it, so the test
// needs only the scores, not the threshold: what makes one score image serve every threshold.
#ifndef UAVRECON_SIM_SLAM_FAST_CORNERS_H_
#define UAVRECON_SIM_SLAM_FAST_CORNERS_H_

#include <span>
#include <vector>

#include <opencv2/core.hpp>

namespace uavrecon::slam {

class FastScores {
 public:
  // The FAST score of every pixel of `area` in `image` (CV_8UC1); pixels scoring below
  // `min_threshold` (in [1, 255]) are stored as 0, which changes no corner at any threshold
  // >= min_threshold. Requires `area` to keep 3 px from the image's border (the circle).
  FastScores(const cv::Mat& image, const cv::Rect& area, int min_threshold);

  // The stored score of pixel (x, y) of the image, which must lie inside area().
  int At(int x, int y) const { return scores_.at<uint8_t>(y - area_.y + 1, x - area_.x + 1); }
  const cv::Rect& area() const { return area_; }

  // Appends the corners at `threshold` (>= the constructor's min_threshold, <= 255) whose
  // suppression looks only at pixels of `window` (inside area()), in row-major order, as
  // KeyPoint(x, y, 7, -1, score) in image coordinates: exactly cv::FAST(image(window grown by
  // 3 px on each side), threshold, true), shifted by the window's origin.
  void AppendCorners(const cv::Rect& window, int threshold, std::vector<cv::KeyPoint>* corners) const;
  // AppendCorners for windows side by side on the same rows [y, y + height): window w spans
  // columns [column_bounds[w], column_bounds[w + 1]) (increasing; one bound more than there
  // are windows) and its corners are appended to corners[w]. The same corners as a call per
  // window, in one pass over each row (ORB's fallback cells along a row of cells).
  void AppendCornersSideBySide(int y, int height, std::span<const int> column_bounds, int threshold,
                               std::span<std::vector<cv::KeyPoint>> corners) const;

 private:
  cv::Rect area_;
  // CV_8UC1, area_'s size plus a 1 px frame of zeros and 32 more zero columns on the right, so
  // that a pixel's 8 neighbours can be loaded 32 at a time anywhere in the area without
  // leaving their row.
  cv::Mat scores_;
};

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_FAST_CORNERS_H_
