#include "sim/slam/fast_corners.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "base/check.h"
#include "base/cpu_features.h"
#include "sim/slam/fast_corners_kernels.h"
#include "sim/slam/fast_corners_lanes.h"

namespace uavrecon::slam {
namespace {

constexpr int kCircle = 16;  // pixels on the circle of radius 3
constexpr int kArc = 9;      // contiguous pixels a corner needs (FAST-9)

// The circle in OpenCV's order (makeOffsets, patternSize 16): (dx, dy), starting below the
// centre and turning clockwise; contiguity is along this order, cyclically.
constexpr std::array<std::array<int, 2>, kCircle> kCircleOffsets = {{
    {0, 3}, {1, 3}, {2, 2}, {3, 1}, {3, 0}, {3, -1}, {2, -2}, {1, -3},
    {0, -3}, {-1, -3}, {-2, -2}, {-3, -1}, {-3, 0}, {-3, 1}, {-2, 2}, {-1, 3}}};

std::array<int, kCircle> CircleSteps(size_t row_step) {
  std::array<int, kCircle> steps;
  for (int k = 0; k < kCircle; ++k) {
    steps[k] = kCircleOffsets[k][0] + kCircleOffsets[k][1] * static_cast<int>(row_step);
  }
  return steps;
}

// The stored score of the pixel at `p`: cornerScore<16> (max over arcs of 9 of the smallest
// difference of one sign, less 1), or 0 below `min_threshold`.
uint8_t ScorePixel(const uint8_t* p, const std::array<int, kCircle>& steps, int min_threshold) {
  const int v = p[0];
  int darker[kCircle], brighter[kCircle];
  for (int k = 0; k < kCircle; ++k) {
    darker[k] = std::max(v - p[steps[k]], 0);
    brighter[k] = std::max(p[steps[k]] - v, 0);
  }
  int best = 0;
  for (int start = 0; start < kCircle; ++start) {
    int darkest = 255, brightest = 255;
    for (int j = 0; j < kArc; ++j) {
      darkest = std::min(darkest, darker[(start + j) % kCircle]);
      brightest = std::min(brightest, brighter[(start + j) % kCircle]);
    }
    best = std::max({best, darkest, brightest});
  }
  const int score = best - 1;
  return static_cast<uint8_t>(score >= min_threshold ? score : 0);
}

// A row's block masks (FastCornerMasksSse2/Avx2) for a run of `width` columns: on the stack
// for runs up to 1008 px (a call per row of fallback cells must not allocate), else on the heap.
class BlockMasks {
 public:
  explicit BlockMasks(int width) : blocks_(width / 16 + 1), heap_(blocks_ > kStackBlocks ? 2 * blocks_ : 0) {}
  uint32_t* candidates() { return blocks_ > kStackBlocks ? heap_.data() : stack_; }
  uint32_t* beats() { return candidates() + (blocks_ > kStackBlocks ? blocks_ : kStackBlocks); }

 private:
  static constexpr int kStackBlocks = 64;
  int blocks_;
  uint32_t stack_[2 * kStackBlocks];
  std::vector<uint32_t> heap_;
};

// One bit per column of a run of `width` columns, set where a window begins or ends; on the
// stack for runs narrower than 1984 px, else on the heap.
class WindowBorders {
 public:
  explicit WindowBorders(int width) : words_(width / 64 + 2), heap_(words_ > kStackWords ? words_ : 0, 0) {}
  void Set(int column) { data()[column / 64] |= uint64_t{1} << (column % 64); }
  // Columns [offset, offset + 32) as bits 0-31.
  uint32_t Bits(int offset) const {
    const uint64_t* words = data();
    const int word = offset / 64, bit = offset % 64;
    return static_cast<uint32_t>(bit == 0 ? words[word] : words[word] >> bit | words[word + 1] << (64 - bit));
  }

 private:
  static constexpr int kStackWords = 32;
  uint64_t* data() { return words_ > kStackWords ? heap_.data() : stack_; }
  const uint64_t* data() const { return words_ > kStackWords ? heap_.data() : stack_; }
  int words_;
  uint64_t stack_[kStackWords] = {};
  std::vector<uint64_t> heap_;
};

}  // namespace

namespace internal {

int ScoreFastRowScalar(const uint8_t* pixels, const int* steps, int width, int min_threshold, uint8_t* out) {
  std::array<int, kCircle> circle;
  std::copy(steps, steps + kCircle, circle.begin());
  for (int x = 0; x < width; ++x) out[x] = ScorePixel(pixels + x, circle, min_threshold);
  return width;
}

int ScoreFastRowSse2(const uint8_t* pixels, const int* steps, int width, int min_threshold, uint8_t* out) {
#if defined(__SSE2__)
  return ScoreRowLanes<Sse2Bytes>(pixels, steps, width, min_threshold, out);
#else
  (void)pixels, (void)steps, (void)width, (void)min_threshold, (void)out;
  return 0;
#endif
}

int FastCornerMasksSse2(const uint8_t* row, const uint8_t* above, const uint8_t* below, int x0, int x1,
                        int threshold, bool neighbours, uint32_t* candidates, uint32_t* beats) {
#if defined(__SSE2__)
  CornerMasksRowLanes<Sse2Bytes>(row, above, below, x0, x1, threshold, neighbours, candidates, beats);
  return Sse2Bytes::kLanes;
#else
  (void)row, (void)above, (void)below, (void)x0, (void)x1, (void)threshold, (void)neighbours, (void)candidates,
      (void)beats;
  return 0;
#endif
}

}  // namespace internal

FastScores::FastScores(const cv::Mat& image, const cv::Rect& area, int min_threshold) : area_(area) {
  UAVRECON_CHECK(image.type() == CV_8UC1);
  UAVRECON_CHECK(area.x >= 3 && area.y >= 3 && area.x + area.width <= image.cols - 3 &&
                 area.y + area.height <= image.rows - 3);
  UAVRECON_CHECK(min_threshold >= 1 && min_threshold <= 255);
  // Every score is written below; only the frame and the spare columns are zeroed (zeroing
  // the whole image was 4% of an extraction's instructions).
  constexpr int kSpareColumns = 32;
  scores_.create(area.height + 2, area.width + 2 + kSpareColumns, CV_8UC1);
  scores_.row(0).setTo(0);
  scores_.row(area.height + 1).setTo(0);
  const std::array<int, kCircle> steps = CircleSteps(image.step);
  const bool avx2 = base::CpuHasAvx2();
  for (int r = 0; r < area.height; ++r) {
    const uint8_t* pixels = image.ptr<uint8_t>(area.y + r) + area.x;
    uint8_t* out = scores_.ptr<uint8_t>(r + 1) + 1;
    const int width = area.width;
    out[-1] = 0;
    std::fill(out + width, out + width + 1 + kSpareColumns, uint8_t{0});
    int x = avx2 ? internal::ScoreFastRowAvx2(pixels, steps.data(), width, min_threshold, out) : 0;
    // The row's tail: one more block ending at the row's end (it recomputes some pixels, to
    // the same scores); 32 wide when AVX2 has scored whole blocks (so width >= 32), else 16.
    if (x > 0 && x < width) {
      internal::ScoreFastRowAvx2(pixels + width - 32, steps.data(), 32, min_threshold, out + width - 32);
      x = width;
    }
    x += internal::ScoreFastRowSse2(pixels + x, steps.data(), width - x, min_threshold, out + x);
#if defined(__SSE2__)
    if (x < width && width >= 16) {
      internal::ScoreFastRowSse2(pixels + width - 16, steps.data(), 16, min_threshold, out + width - 16);
      x = width;
    }
#endif
    x += internal::ScoreFastRowScalar(pixels + x, steps.data(), width - x, min_threshold, out + x);
  }
}

void FastScores::AppendCorners(const cv::Rect& window, int threshold, std::vector<cv::KeyPoint>* corners) const {
  const int bounds[2] = {window.x, window.x + window.width};
  AppendCornersSideBySide(window.y, window.height, bounds, threshold, {corners, 1});
}

void FastScores::AppendCornersSideBySide(int y, int height, std::span<const int> column_bounds, int threshold,
                                         std::span<std::vector<cv::KeyPoint>> corners) const {
  UAVRECON_CHECK(column_bounds.size() >= 2 && column_bounds.size() == corners.size() + 1 && height >= 1);
  for (size_t w = 1; w < column_bounds.size(); ++w) UAVRECON_CHECK(column_bounds[w] > column_bounds[w - 1]);
  const cv::Rect whole(column_bounds.front(), y, column_bounds.back() - column_bounds.front(), height);
  UAVRECON_CHECK((whole & area_) == whole);
  UAVRECON_CHECK(threshold >= 1 && threshold <= 255);
  // Coordinates in scores_ (which has a 1 px frame): the run's columns [x0, x1), rows [y0, y1),
  // and window w's columns [bound(w), bound(w + 1)).
  const int x0 = whole.x - area_.x + 1, x1 = x0 + whole.width;
  const int y0 = whole.y - area_.y + 1, y1 = y0 + whole.height;
  const int windows = static_cast<int>(corners.size());
  auto bound = [&](int w) { return column_bounds[w] - area_.x + 1; };
  const bool avx2 = base::CpuHasAvx2();
  BlockMasks masks(whole.width);
  uint32_t* const candidates = masks.candidates();
  uint32_t* const beats = masks.beats();
  // The windows' first and last columns: where the block masks' "beats its neighbours" does
  // not apply.
  WindowBorders borders(whole.width);
  for (int w = 0; w < windows; ++w) {
    borders.Set(bound(w) - x0);
    borders.Set(bound(w + 1) - 1 - x0);
  }
  auto emit = [&](int w, int x, int row_y, uint8_t s) {
    corners[w].emplace_back(static_cast<float>(x - 1 + area_.x), static_cast<float>(row_y - 1 + area_.y), 7.f, -1.f,
                             static_cast<float>(s));
  };
  for (int row_y = y0; row_y < y1; ++row_y) {
    const uint8_t* row = scores_.ptr<uint8_t>(row_y);
    const uint8_t* above = scores_.ptr<uint8_t>(row_y - 1);
    const uint8_t* below = scores_.ptr<uint8_t>(row_y + 1);
    // The suppression within window w, whose columns are [begin, end): neighbours outside it
    // count as 0.
    auto consider = [&](int w, int begin, int end, int x) {
      const uint8_t s = row[x];
      if (s < threshold) return;
      const int left = std::max(x - 1, begin), right = std::min(x + 1, end - 1);
      for (int n = left; n <= right; ++n) {
        if ((row_y > y0 && above[n] >= s) || (row_y + 1 < y1 && below[n] >= s) || (n != x && row[n] >= s)) return;
      }
      emit(w, x, row_y, s);
    };
    // Block by block (32 or 16 columns), the last masked to the run: lanes reaching the
    // threshold, and whether each beats all 8 neighbours. Inside a window that is the answer;
    // on its border (its first and last column, and the run's first and last row), where some
    // neighbours do not count, `consider` decides. (Loads may run up to 32 bytes past the run,
    // into the spare zero columns of scores_: those lanes are masked.)
    const bool border_row = row_y == y0 || row_y + 1 == y1;
    const int lanes = avx2 ? internal::FastCornerMasksAvx2(row, above, below, x0, x1, threshold, !border_row,
                                                          candidates, beats)
                           : internal::FastCornerMasksSse2(row, above, below, x0, x1, threshold, !border_row,
                                                          candidates, beats);
    int w = 0, begin = bound(0), end = bound(1);
    auto window_of = [&](int x) {
      while (x >= end) {
        ++w;
        begin = end;
        end = bound(w + 1);
      }
    };
    int x = x0;
    for (int b = 0; lanes > 0 && x < x1; x += lanes, ++b) {
      const int n = std::min(lanes, x1 - x);
      const uint32_t in_run = n == 32 ? 0xffffffffu : (1u << n) - 1;
      const uint32_t found = candidates[b] & in_run;
      if (found == 0) continue;
      const uint32_t on_border = border_row ? 0xffffffffu : borders.Bits(x - x0);
      for (uint32_t todo = found & (beats[b] | on_border); todo != 0; todo &= todo - 1) {
        const int lane = __builtin_ctz(todo);
        window_of(x + lane);
        if ((on_border >> lane) & 1u) {
          consider(w, begin, end, x + lane);
        } else {
          emit(w, x + lane, row_y, row[x + lane]);
        }
      }
    }
    for (; x < x1; ++x) {
      window_of(x);
      consider(w, begin, end, x);
    }
  }
}

}  // namespace uavrecon::slam
