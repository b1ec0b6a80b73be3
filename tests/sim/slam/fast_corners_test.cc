// FastScores against cv::FAST itself: the same corners, scores and order on images built to
// have many corners and many tied scores, over windows of every shape the ORB extractor uses
// (whole levels, 30 px cells, slivers narrower than one 16-pixel block) and thresholds from 1
// to 255.
#include "sim/slam/fast_corners.h"

#include <random>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "base/cpu_features.h"
#include "gtest/gtest.h"
#include "sim/slam/fast_corners_kernels.h"

namespace uavrecon::slam {
namespace {

// Noise (every other pixel a corner at low thresholds), blurred noise (smooth corners, few
// ties), and 4-level blocks with sparse spikes (flat areas and many tied scores).
std::vector<cv::Mat> TestImages() {
  std::mt19937 rng(7);
  std::vector<cv::Mat> images;
  cv::Mat noise(120, 150, CV_8UC1);
  cv::randu(noise, 0, 256);
  images.push_back(noise);
  cv::Mat blurred;
  cv::GaussianBlur(noise, blurred, cv::Size(5, 5), 1.2);
  images.push_back(blurred);
  cv::Mat blocks(97, 133, CV_8UC1);
  std::uniform_int_distribution<int> spike(0, 40);
  for (int y = 0; y < blocks.rows; ++y) {
    for (int x = 0; x < blocks.cols; ++x) {
      blocks.at<uint8_t>(y, x) = static_cast<uint8_t>(60 * (((x / 5) + (y / 7) * 3) % 4) + (spike(rng) == 0 ? 15 : 0));
    }
  }
  images.push_back(blocks);
  return images;
}

// What cv::FAST returns on image(window grown by 3 px), in image coordinates.
std::vector<cv::KeyPoint> OpenCvCorners(const cv::Mat& image, const cv::Rect& window, int threshold) {
  const cv::Rect roi(window.x - 3, window.y - 3, window.width + 6, window.height + 6);
  std::vector<cv::KeyPoint> corners;
  cv::FAST(image(roi), corners, threshold, true);
  for (auto& k : corners) {
    k.pt.x += static_cast<float>(roi.x);
    k.pt.y += static_cast<float>(roi.y);
  }
  return corners;
}

void ExpectSameCorners(const std::vector<cv::KeyPoint>& expected, const std::vector<cv::KeyPoint>& actual,
                       const std::string& where) {
  ASSERT_EQ(expected.size(), actual.size()) << where;
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(expected[i].pt, actual[i].pt) << where << " corner " << i;
    EXPECT_EQ(expected[i].response, actual[i].response) << where << " corner " << i;
    EXPECT_EQ(expected[i].size, actual[i].size) << where;
    EXPECT_EQ(expected[i].angle, actual[i].angle) << where;
    EXPECT_EQ(expected[i].octave, actual[i].octave) << where;
    EXPECT_EQ(expected[i].class_id, actual[i].class_id) << where;
  }
}

TEST(FastScoresTest, WholeAreaGivesOpenCvsCornersAtEveryThreshold) {
  int images_with_corners = 0;
  for (const cv::Mat& image : TestImages()) {
    const cv::Rect area(3, 3, image.cols - 6, image.rows - 6);
    const FastScores scores(image, area, 1);
    for (const int threshold : {1, 2, 7, 20, 40, 100, 200, 254, 255}) {
      std::vector<cv::KeyPoint> ours;
      scores.AppendCorners(area, threshold, &ours);
      ExpectSameCorners(OpenCvCorners(image, area, threshold), ours,
                        "threshold " + std::to_string(threshold) + " image " + std::to_string(image.cols));
      if (threshold == 20 && ours.size() >= 20) ++images_with_corners;
    }
  }
  EXPECT_EQ(images_with_corners, 3);  // the comparison is not between empty lists
}

TEST(FastScoresTest, EveryWindowSuppressesOnlyWithinItself) {
  std::mt19937 rng(11);
  for (const cv::Mat& image : TestImages()) {
    const cv::Rect area(3, 3, image.cols - 6, image.rows - 6);
    const FastScores scores(image, area, 5);
    std::uniform_int_distribution<int> x(area.x, area.x + area.width - 1), y(area.y, area.y + area.height - 1);
    for (int trial = 0; trial < 300; ++trial) {
      const int x0 = x(rng), y0 = y(rng);
      std::uniform_int_distribution<int> width(1, area.x + area.width - x0), height(1, area.y + area.height - y0);
      const cv::Rect window(x0, y0, width(rng), trial % 3 == 0 ? std::min(30, height(rng)) : height(rng));
      const int threshold = 5 + trial % 30;
      std::vector<cv::KeyPoint> ours;
      scores.AppendCorners(window, threshold, &ours);
      ExpectSameCorners(OpenCvCorners(image, window, threshold), ours,
                        "window (" + std::to_string(window.x) + ", " + std::to_string(window.y) + ", " +
                            std::to_string(window.width) + ", " + std::to_string(window.height) + ") threshold " +
                            std::to_string(threshold));
    }
  }
}

// Windows side by side on the same rows (ORB's fallback cells along a row of cells) give each
// window the corners of a call of its own, cv::FAST's, in the same order: windows 1 to 40 px
// wide, runs of 1 to 12, from the area's left edge to its right.
TEST(FastScoresTest, WindowsSideBySideGiveEachItsOwnCorners) {
  std::mt19937 rng(12);
  size_t corners_found = 0;
  for (const cv::Mat& image : TestImages()) {
    const cv::Rect area(3, 3, image.cols - 6, image.rows - 6);
    const FastScores scores(image, area, 5);
    for (int trial = 0; trial < 120; ++trial) {
      const int threshold = 5 + trial % 30;
      std::uniform_int_distribution<int> width(1, trial % 4 == 0 ? 3 : 40), count(1, 12);
      // Window w spans [bounds[w], bounds[w + 1]); the run may reach the area's right edge.
      std::vector<int> bounds{trial % 5 == 0 ? area.x : area.x + static_cast<int>(rng() % 60)};
      for (int w = count(rng); w > 0 && bounds.back() < area.x + area.width; --w) {
        bounds.push_back(std::min(bounds.back() + width(rng), area.x + area.width));
      }
      if (bounds.size() < 2) continue;
      const int y0 = area.y + static_cast<int>(rng() % (area.height - 1));
      const int height = std::min(1 + static_cast<int>(rng() % 30), area.y + area.height - y0);
      std::vector<std::vector<cv::KeyPoint>> side_by_side(bounds.size() - 1);
      scores.AppendCornersSideBySide(y0, height, bounds, threshold, side_by_side);
      for (size_t w = 0; w + 1 < bounds.size(); ++w) {
        const cv::Rect window(bounds[w], y0, bounds[w + 1] - bounds[w], height);
        ExpectSameCorners(OpenCvCorners(image, window, threshold), side_by_side[w],
                          "trial " + std::to_string(trial) + " window " + std::to_string(w));
        corners_found += side_by_side[w].size();
      }
    }
  }
  EXPECT_GT(corners_found, 1000u);  // the comparison is not between empty lists
}

// A narrow area has no 16-pixel block: the scalar scores must agree with the vector ones.
TEST(FastScoresTest, NarrowAreasScoreLikeWideOnes) {
  for (const cv::Mat& image : TestImages()) {
    const cv::Rect wide(3, 3, image.cols - 6, image.rows - 6);
    const FastScores all(image, wide, 1);
    for (const int width : {1, 7, 15, 16, 17, 31}) {
      const cv::Rect narrow(20, 4, width, image.rows - 8);
      const FastScores part(image, narrow, 1);
      for (int y = narrow.y; y < narrow.y + narrow.height; ++y) {
        for (int x = narrow.x; x < narrow.x + narrow.width; ++x) {
          ASSERT_EQ(part.At(x, y), all.At(x, y)) << "width " << width << " at (" << x << ", " << y << ")";
        }
      }
    }
  }
}

// Each vector kernel against the scalar score, byte for byte, on every row of every test image
// (the circle's offsets as OpenCV's makeOffsets lays them out).
TEST(FastScoresTest, VectorKernelsScoreLikeTheScalarOne) {
  using Kernel = int (*)(const uint8_t*, const int*, int, int, uint8_t*);
  std::vector<std::pair<std::string, Kernel>> kernels = {{"SSE2", &internal::ScoreFastRowSse2}};
  if (base::CpuHasAvx2()) kernels.emplace_back("AVX2", &internal::ScoreFastRowAvx2);
  const int circle[16][2] = {{0, 3}, {1, 3}, {2, 2}, {3, 1}, {3, 0}, {3, -1}, {2, -2}, {1, -3},
                             {0, -3}, {-1, -3}, {-2, -2}, {-3, -1}, {-3, 0}, {-3, 1}, {-2, 2}, {-1, 3}};
  int compared = 0;
  for (const cv::Mat& image : TestImages()) {
    int steps[16];
    for (int k = 0; k < 16; ++k) steps[k] = circle[k][0] + circle[k][1] * static_cast<int>(image.step);
    const int width = image.cols - 6;
    for (const int min_threshold : {1, 7, 20}) {
      for (int y = 3; y < image.rows - 3; ++y) {
        const uint8_t* pixels = image.ptr<uint8_t>(y) + 3;
        std::vector<uint8_t> expected(width), got(width);
        ASSERT_EQ(internal::ScoreFastRowScalar(pixels, steps, width, min_threshold, expected.data()), width);
        for (const auto& [name, kernel] : kernels) {
          const int done = kernel(pixels, steps, width, min_threshold, got.data());
          ASSERT_GE(done, width - 31) << name;
          for (int x = 0; x < done; ++x) {
            ASSERT_EQ(got[x], expected[x]) << name << " row " << y << " x " << x << " min " << min_threshold;
          }
          compared += done;
        }
      }
    }
  }
  EXPECT_GT(compared, 80000);
}

TEST(FastScoresTest, CornerMaskKernelsFollowTheirDefinition) {
  using Kernel = int (*)(const uint8_t*, const uint8_t*, const uint8_t*, int, int, int, bool, uint32_t*, uint32_t*);
  std::vector<std::pair<std::string, Kernel>> kernels = {{"SSE2", &internal::FastCornerMasksSse2}};
  if (base::CpuHasAvx2()) kernels.emplace_back("AVX2", &internal::FastCornerMasksAvx2);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> score(0, 40);
  constexpr int kWidth = 150, kPad = 40;
  std::vector<uint8_t> rows(3 * (kWidth + 2 * kPad));
  for (uint8_t& v : rows) v = static_cast<uint8_t>(score(rng) < 30 ? 0 : score(rng));  // sparse, tied scores
  const uint8_t* above = rows.data() + kPad;
  const uint8_t* row = above + kWidth + 2 * kPad;
  const uint8_t* below = row + kWidth + 2 * kPad;
  int checked = 0;
  for (const auto& [name, kernel] : kernels) {
    for (const auto& [x0, x1] : {std::pair{1, 149}, std::pair{5, 40}, std::pair{30, 33}, std::pair{17, 97}}) {
      for (const int threshold : {1, 12, 35}) {
        for (const bool neighbours : {false, true}) {
          uint32_t candidates[16], beats[16];
          const int lanes = kernel(row, above, below, x0, x1, threshold, neighbours, candidates, beats);
          ASSERT_GT(lanes, 0) << name;
          for (int x = x0; x < x1; ++x) {
            const int b = (x - x0) / lanes, lane = (x - x0) % lanes;
            const int s = row[x];
            ASSERT_EQ((candidates[b] >> lane) & 1u, s >= threshold ? 1u : 0u) << name << " x " << x;
            if (!neighbours || s < threshold) continue;
            bool beats_all = true;
            for (int n = x - 1; n <= x + 1; ++n) {
              beats_all = beats_all && above[n] < s && below[n] < s && (n == x || row[n] < s);
            }
            ASSERT_EQ((beats[b] >> lane) & 1u, beats_all ? 1u : 0u) << name << " x " << x;
            ++checked;
          }
        }
      }
    }
  }
  // 118 checks a kernel: the bound holds with the SSE2 kernel alone (a CPU without AVX2).
  EXPECT_GT(checked, 100 * static_cast<int>(kernels.size()));
}

}  // namespace
}  // namespace uavrecon::slam
