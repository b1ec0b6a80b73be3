#include "sim/slam/fast_corners.h"

#include <algorithm>
#include <array>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "base/check.h"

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

#if defined(__SSE2__)
// max over the 16 arcs of 9 of the arc's minimum, per lane: minima of 2, 4, 8, then 9.
__m128i BestArcMinimum(const __m128i (&d)[kCircle]) {
  __m128i m2[kCircle], m4[kCircle];
  for (int k = 0; k < kCircle; ++k) m2[k] = _mm_min_epu8(d[k], d[(k + 1) % kCircle]);
  for (int k = 0; k < kCircle; ++k) m4[k] = _mm_min_epu8(m2[k], m2[(k + 2) % kCircle]);
  __m128i best = _mm_setzero_si128();
  for (int k = 0; k < kCircle; ++k) {
    const __m128i m8 = _mm_min_epu8(m4[k], m4[(k + 4) % kCircle]);
    best = _mm_max_epu8(best, _mm_min_epu8(m8, d[(k + 8) % kCircle]));
  }
  return best;
}

// ScorePixel for the 16 pixels from `p`, stored at `out`.
void Score16(const uint8_t* p, const std::array<int, kCircle>& steps, __m128i min_threshold, uint8_t* out) {
  const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  auto at = [&](int k) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + steps[k])); };
  // Any arc of 9 holds two neighbouring compass points (0, 4, 8, 12): a corner at the lowest
  // threshold has both beyond it on one side. Most blocks stop here.
  const __m128i c0 = at(0), c4 = at(4), c8 = at(8), c12 = at(12);
  auto pair_min = [&](__m128i a, __m128i b) {
    const __m128i dark = _mm_min_epu8(_mm_subs_epu8(v, a), _mm_subs_epu8(v, b));
    const __m128i bright = _mm_min_epu8(_mm_subs_epu8(a, v), _mm_subs_epu8(b, v));
    return _mm_max_epu8(dark, bright);
  };
  const __m128i quick = _mm_max_epu8(_mm_max_epu8(pair_min(c0, c4), pair_min(c4, c8)),
                                     _mm_max_epu8(pair_min(c8, c12), pair_min(c12, c0)));
  // A corner at t needs differences of t + 1: quick > min_threshold.
  const __m128i zero = _mm_setzero_si128();
  if (_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_subs_epu8(quick, min_threshold), zero)) == 0xffff) {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out), zero);
    return;
  }
  __m128i darker[kCircle], brighter[kCircle];
  for (int k = 0; k < kCircle; ++k) {
    const __m128i x = at(k);
    darker[k] = _mm_subs_epu8(v, x);
    brighter[k] = _mm_subs_epu8(x, v);
  }
  const __m128i best = _mm_max_epu8(BestArcMinimum(darker), BestArcMinimum(brighter));
  const __m128i score = _mm_subs_epu8(best, _mm_set1_epi8(1));
  const __m128i kept = _mm_cmpeq_epi8(_mm_max_epu8(score, min_threshold), score);  // score >= min
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm_and_si128(score, kept));
}
#endif

}  // namespace

FastScores::FastScores(const cv::Mat& image, const cv::Rect& area, int min_threshold)
    : area_(area), scores_(area.height + 2, area.width + 2, CV_8UC1, cv::Scalar(0)) {
  UAVRECON_CHECK(image.type() == CV_8UC1);
  UAVRECON_CHECK(area.x >= 3 && area.y >= 3 && area.x + area.width <= image.cols - 3 &&
                 area.y + area.height <= image.rows - 3);
  UAVRECON_CHECK(min_threshold >= 1 && min_threshold <= 255);
  const std::array<int, kCircle> steps = CircleSteps(image.step);
  for (int r = 0; r < area.height; ++r) {
    const uint8_t* pixels = image.ptr<uint8_t>(area.y + r) + area.x;
    uint8_t* out = scores_.ptr<uint8_t>(r + 1) + 1;
    int x = 0;
#if defined(__SSE2__)
    const __m128i threshold = _mm_set1_epi8(static_cast<char>(min_threshold));
    for (; x + 16 <= area.width; x += 16) Score16(pixels + x, steps, threshold, out + x);
    // The row's tail: one more block ending at the row's end (it recomputes some pixels).
    if (x < area.width && area.width >= 16) {
      x = area.width - 16;
      Score16(pixels + x, steps, threshold, out + x);
      x = area.width;
    }
#endif
    for (; x < area.width; ++x) out[x] = ScorePixel(pixels + x, steps, min_threshold);
  }
}

void FastScores::AppendCorners(const cv::Rect& window, int threshold, std::vector<cv::KeyPoint>* corners) const {
  UAVRECON_CHECK((window & area_) == window);
  UAVRECON_CHECK(threshold >= 1 && threshold <= 255);
  // Window coordinates in scores_ (which has a 1 px frame).
  const int x0 = window.x - area_.x + 1, x1 = x0 + window.width;
  const int y0 = window.y - area_.y + 1, y1 = y0 + window.height;
  auto emit = [&](int x, int y, uint8_t s) {
    corners->emplace_back(static_cast<float>(x - 1 + area_.x), static_cast<float>(y - 1 + area_.y), 7.f, -1.f,
                          static_cast<float>(s));
  };
  for (int y = y0; y < y1; ++y) {
    const uint8_t* row = scores_.ptr<uint8_t>(y);
    const uint8_t* above = scores_.ptr<uint8_t>(y - 1);
    const uint8_t* below = scores_.ptr<uint8_t>(y + 1);
    // The suppression within the window: neighbours outside it count as 0.
    auto consider = [&](int x) {
      const uint8_t s = row[x];
      if (s < threshold) return;
      const int left = std::max(x - 1, x0), right = std::min(x + 1, x1 - 1);
      for (int n = left; n <= right; ++n) {
        if ((y > y0 && above[n] >= s) || (y + 1 < y1 && below[n] >= s) || (n != x && row[n] >= s)) return;
      }
      emit(x, y, s);
    };
    int x = x0;
#if defined(__SSE2__)
    // 16 at a time: lanes reaching the threshold, and whether each beats all 8 neighbours.
    // Inside the window that is the answer; on its border, where some neighbours do not
    // count, `consider` decides.
    const bool border_row = y == y0 || y + 1 == y1;
    const __m128i t = _mm_set1_epi8(static_cast<char>(threshold));
    auto load = [](const uint8_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); };
    for (; x + 16 <= x1; x += 16) {
      const __m128i s = load(row + x);
      const unsigned candidates = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_max_epu8(s, t), s)));
      if (candidates == 0) continue;
      unsigned on_border = 0xffffu;
      unsigned beats = 0;
      if (!border_row) {
        __m128i neighbours = _mm_max_epu8(load(row + x - 1), load(row + x + 1));
        for (const uint8_t* r : {above, below}) {
          neighbours = _mm_max_epu8(neighbours, _mm_max_epu8(load(r + x - 1), load(r + x)));
          neighbours = _mm_max_epu8(neighbours, load(r + x + 1));
        }
        const __m128i beaten = _mm_cmpeq_epi8(_mm_max_epu8(neighbours, s), neighbours);  // neighbour >= s
        beats = ~static_cast<unsigned>(_mm_movemask_epi8(beaten)) & 0xffffu;
        on_border = (x == x0 ? 1u : 0u) | (x + 16 == x1 ? 0x8000u : 0u);
      }
      for (unsigned todo = candidates & (beats | on_border); todo != 0; todo &= todo - 1) {
        const int lane = __builtin_ctz(todo);
        if ((on_border >> lane) & 1u) {
          consider(x + lane);
        } else {
          emit(x + lane, y, row[x + lane]);
        }
      }
    }
#endif
    for (; x < x1; ++x) consider(x);
  }
}

}  // namespace uavrecon::slam
