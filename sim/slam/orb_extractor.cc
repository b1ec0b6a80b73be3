#include "sim/slam/orb_extractor.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "base/check.h"
#include "sim/slam/descriptor_blur.h"
#include "sim/slam/fast_corners.h"
#include "sim/slam/pyramid_resize.h"

namespace uavrecon::slam {
namespace {

// The pixel offsets (x + y step) of the two ends of each of the 256 tests of a rotated pattern,
// for rows `step` bytes apart: 2 * 256 values, ends of test i at 2i and 2i + 1. SSE2 takes four
// tests (16 bytes) at a time, sign-extends them to 16 bits and weighs (x, y) pairs by (1, step),
// for steps that fit a signed 16-bit weight.
void PatternOffsets(const std::array<int8_t, 4>* rotated, int step, int32_t* offsets) {
  static_assert(sizeof(std::array<int8_t, 4>) == 4);
  int test = 0;
#if defined(__SSE2__)
  if (step <= INT16_MAX) {
    const __m128i weights = _mm_set1_epi32(static_cast<int>((static_cast<uint32_t>(step) << 16) | 1u));
    for (; test < 256; test += 4) {
      const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(rotated + test));
      const __m128i low = _mm_srai_epi16(_mm_unpacklo_epi8(bytes, bytes), 8);
      const __m128i high = _mm_srai_epi16(_mm_unpackhi_epi8(bytes, bytes), 8);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(offsets + 2 * test), _mm_madd_epi16(low, weights));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(offsets + 2 * test + 4), _mm_madd_epi16(high, weights));
    }
  }
#endif
  for (; test < 256; ++test) {
    const auto& p = rotated[test];
    offsets[2 * test] = p[1] * step + p[0];
    offsets[2 * test + 1] = p[3] * step + p[2];
  }
}

constexpr int kEdge = 19;               // keypoints keep this margin from the level border
constexpr int kFastCell_px = 30;        // threshold fallback cells (ORB-SLAM2)
constexpr int kPatternRadius = 13;      // BRIEF tests stay inside this radius when steered

// Box-Muller from mt19937's exactly specified output: the pattern is the same everywhere.
double Gaussian(std::mt19937* rng) {
  const double u1 = ((*rng)() + 1.0) / 4294967297.0;
  const double u2 = ((*rng)() + 1.0) / 4294967297.0;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

// For each row of a level of `size`, the hull of the columns the BRIEF tests of `keypoints` can
// read there: kPatternRadius around each (whole-pixel) keypoint, clipped to the level.
std::vector<ColumnSpan> PatchSpans(const cv::Size& size, const std::vector<cv::KeyPoint>& keypoints) {
  // Hulls start empty as {INT_MAX, INT_MIN}, so that min and max grow them without a branch.
  constexpr ColumnSpan kNone{std::numeric_limits<int>::max(), std::numeric_limits<int>::min()};
  std::vector<ColumnSpan> spans(size.height, kNone);
  for (const cv::KeyPoint& k : keypoints) {
    const int cx = static_cast<int>(std::lround(k.pt.x)), cy = static_cast<int>(std::lround(k.pt.y));
    const int begin = std::max(cx - kPatternRadius, 0), end = std::min(cx + kPatternRadius + 1, size.width);
    const int y_end = std::min(cy + kPatternRadius + 1, size.height);
    for (int y = std::max(cy - kPatternRadius, 0); y < y_end; ++y) {
      spans[y].begin = std::min(spans[y].begin, begin);
      spans[y].end = std::max(spans[y].end, end);
    }
  }
  for (ColumnSpan& span : spans) {
    if (span.begin >= span.end) span = ColumnSpan{0, 0};
  }
  return spans;
}

}  // namespace

PyramidScales MakePyramidScales(int levels, double scale_factor) {
  PyramidScales s;
  s.scale_factor = scale_factor;
  s.log_scale_factor = std::log(scale_factor);
  double scale = 1.0;
  for (int l = 0; l < levels; ++l) {
    s.scale.push_back(scale);
    s.inv_sigma2.push_back(1.0 / (scale * scale));
    scale *= scale_factor;
  }
  return s;
}

OrbExtractor::OrbExtractor(const OrbExtractorOptions& options)
    : options_(options), scales_(MakePyramidScales(options.pyramid_levels, options.scale_factor)) {
  // Features per level fall geometrically with the level's area share (ORB-SLAM).
  const double factor = 1.0 / options_.scale_factor;
  double desired = options_.num_features * (1 - factor) /
                   (1 - std::pow(factor, options_.pyramid_levels));
  int total = 0;
  for (int l = 0; l < options_.pyramid_levels - 1; ++l) {
    features_per_level_.push_back(static_cast<int>(std::lround(desired)));
    total += features_per_level_.back();
    desired *= factor;
  }
  features_per_level_.push_back(std::max(options_.num_features - total, 0));

  // Gaussian test pattern (BRIEF's G II: sigma^2 = S^2 / 25 for a patch of side S = 31).
  std::mt19937 rng(0x0123u);
  const double sigma = 31.0 / 5.0;
  while (pattern_.size() < 256) {
    std::array<int8_t, 4> p;
    bool inside = true;
    for (int k = 0; k < 4; k += 2) {
      const int x = static_cast<int>(std::lround(Gaussian(&rng) * sigma));
      const int y = static_cast<int>(std::lround(Gaussian(&rng) * sigma));
      if (x * x + y * y > kPatternRadius * kPatternRadius) inside = false;
      p[k] = static_cast<int8_t>(x);
      p[k + 1] = static_cast<int8_t>(y);
    }
    if (inside && (p[0] != p[2] || p[1] != p[3])) pattern_.push_back(p);
  }
  rotated_patterns_.resize(360 * 256);
  for (int degree = 0; degree < 360; ++degree) {
    const double a = degree * M_PI / 180.0, ca = std::cos(a), sa = std::sin(a);
    for (int bit = 0; bit < 256; ++bit) {
      auto& r = rotated_patterns_[degree * 256 + bit];
      for (int k = 0; k < 4; k += 2) {
        const int x = pattern_[bit][k], y = pattern_[bit][k + 1];
        r[k] = static_cast<int8_t>(std::lround(ca * x - sa * y));
        r[k + 1] = static_cast<int8_t>(std::lround(sa * x + ca * y));
        // What PatchSpans relies on: a rotation keeps |r| <= kPatternRadius, and so each
        // coordinate, rounded.
        UAVRECON_CHECK(std::abs(r[k]) <= kPatternRadius && std::abs(r[k + 1]) <= kPatternRadius);
      }
    }
  }
}

OrbFeatures OrbExtractor::Extract(const cv::Mat& image) const {
  OrbExtraction extraction = BeginExtraction(image);
  for (int l = 0; l < options_.pyramid_levels; ++l) ExtractLevel(l, &extraction);
  return FinishExtraction(std::move(extraction));
}

OrbExtraction OrbExtractor::BeginExtraction(const cv::Mat& image) const {
  OrbExtraction extraction = StartExtraction(image);
  BuildPyramid(&extraction);
  return extraction;
}

OrbExtraction OrbExtractor::StartExtraction(const cv::Mat& image) const {
  OrbExtraction extraction;
  OrbFeatures& out = extraction.features;
  const int levels = options_.pyramid_levels;
  out.pyramid.resize(levels);
  out.pyramid[0] = image;
  for (int l = 0; l < levels; ++l) {
    // The size BuildPyramid gives level l (PyramidResize, as cv::resize, makes exactly the
    // size asked for).
    const cv::Size size = LevelSize(image.size(), l);
    out.ratio_x.push_back(static_cast<double>(image.cols) / size.width);
    out.ratio_y.push_back(static_cast<double>(image.rows) / size.height);
  }
  extraction.level_keypoints.resize(levels);
  extraction.level_descriptors.resize(levels);
  return extraction;
}

void OrbExtractor::BuildPyramid(OrbExtraction* extraction) const {
  std::vector<cv::Mat>& pyramid = extraction->features.pyramid;
  const cv::Size image_size = pyramid[0].size();
  for (int l = 1; l < options_.pyramid_levels; ++l) {
    // Bilinear from the previous level (ORB-SLAM), cv::resize's bits (pyramid_resize.h). It
    // maps destination x to source (x + 0.5) r - 0.5, and these maps compose, so level
    // coordinates map to level 0 by the exact ratio of the image widths (heights).
    pyramid[l] = PyramidResize(pyramid[l - 1], LevelSize(image_size, l));
  }
}

cv::Size OrbExtractor::LevelSize(const cv::Size& image_size, int level) const {
  if (level == 0) return image_size;
  return cv::Size(static_cast<int>(std::lround(image_size.width / scales_.scale[level])),
                  static_cast<int>(std::lround(image_size.height / scales_.scale[level])));
}

void OrbExtractor::ExtractLevel(int l, OrbExtraction* extraction) const {
  const cv::Mat& level = extraction->features.pyramid[l];
  if (level.cols <= 2 * kEdge + 4 || level.rows <= 2 * kEdge + 4) return;
  const int wanted = features_per_level_[l];
  const std::vector<cv::KeyPoint> candidates = DetectCorners(level);
  if (wanted <= 0 || candidates.empty()) return;
  Describe(l, level, SpreadEvenly(level, candidates, wanted), extraction->features.ratio_x[l],
           extraction->features.ratio_y[l], &extraction->level_keypoints[l], &extraction->level_descriptors[l]);
}

OrbFeatures OrbExtractor::FinishExtraction(OrbExtraction extraction) const {
  OrbFeatures out = std::move(extraction.features);
  for (int l = 0; l < options_.pyramid_levels; ++l) {
    out.keypoints.insert(out.keypoints.end(), extraction.level_keypoints[l].begin(),
                         extraction.level_keypoints[l].end());
    out.descriptors.insert(out.descriptors.end(), extraction.level_descriptors[l].begin(),
                           extraction.level_descriptors[l].end());
  }
  return out;
}

std::vector<cv::KeyPoint> OrbExtractor::DetectCorners(const cv::Mat& level) const {
  // FAST at the initial threshold over the level; in 30 px cells where it finds nothing, FAST
  // again at the low threshold on that cell only (ORB-SLAM2's fallback). One score image
  // serves both (fast_corners.h): the corners are those of cv::FAST on the level, and on each
  // fallback cell with its 3 px ring, bit for bit.
  // Scores only where keypoints may lie: the edge margin less the 1 px of the non-maximum
  // neighbours, so the corners found are those of the whole level.
  const int score_margin = kEdge - 1;
  const cv::Rect scored(score_margin, score_margin, level.cols - 2 * score_margin, level.rows - 2 * score_margin);
  const FastScores scores(level, scored, std::min(options_.fast_threshold_min, options_.fast_threshold_initial));
  // The strong corners inside the edge margin, kept in place and in order; the fallback cells'
  // corners are appended after them.
  std::vector<cv::KeyPoint> candidates;
  scores.AppendCorners(scored, options_.fast_threshold_initial, &candidates);
  const int fast_cols = (level.cols + kFastCell_px - 1) / kFastCell_px;
  const int fast_rows = (level.rows + kFastCell_px - 1) / kFastCell_px;
  std::vector<char> has_strong(fast_cols * fast_rows, 0);
  auto inside = [&](const cv::KeyPoint& k) {
    return k.pt.x >= kEdge && k.pt.y >= kEdge && k.pt.x < level.cols - kEdge &&
           k.pt.y < level.rows - kEdge;
  };
  size_t strong = 0;
  for (const cv::KeyPoint& k : candidates) {
    if (!inside(k)) continue;
    has_strong[static_cast<int>(k.pt.y) / kFastCell_px * fast_cols +
               static_cast<int>(k.pt.x) / kFastCell_px] = 1;
    candidates[strong++] = k;
  }
  candidates.resize(strong);
  // Each run of neighbouring fallback cells along a row of cells in one pass over its rows
  // (each cell's suppression still looks at the cell alone), their corners then appended cell
  // by cell: the order of a call per cell.
  std::vector<int> run_bounds;  // the run's cells' first columns, then its end
  std::vector<std::vector<cv::KeyPoint>> run_corners;
  for (int cy = 0; cy < fast_rows; ++cy) {
    // The cells' part inside the edge margin.
    const int y0 = std::max(cy * kFastCell_px, kEdge), y1 = std::min((cy + 1) * kFastCell_px, level.rows - kEdge);
    if (y1 <= y0) continue;
    for (int cx = 0; cx < fast_cols;) {
      int end = cx;
      run_bounds.clear();
      for (; end < fast_cols && !has_strong[cy * fast_cols + end]; ++end) {
        const int x0 = std::max(end * kFastCell_px, kEdge), x1 = std::min((end + 1) * kFastCell_px, level.cols - kEdge);
        if (x1 > x0) run_bounds.push_back(x0);
      }
      if (!run_bounds.empty()) {
        run_bounds.push_back(std::min(end * kFastCell_px, level.cols - kEdge));
        const size_t cells = run_bounds.size() - 1;
        run_corners.resize(std::max(run_corners.size(), cells));
        for (size_t w = 0; w < cells; ++w) run_corners[w].clear();
        scores.AppendCornersSideBySide(y0, y1 - y0, run_bounds, options_.fast_threshold_min,
                                       std::span(run_corners.data(), cells));
        for (size_t w = 0; w < cells; ++w) {
          candidates.insert(candidates.end(), run_corners[w].begin(), run_corners[w].end());
        }
      }
      cx = end + 1;  // past the run and the cell with strong corners that ends it
    }
  }
  return candidates;
}

std::vector<cv::KeyPoint> OrbExtractor::SpreadEvenly(const cv::Mat& level, const std::vector<cv::KeyPoint>& candidates,
                                                     int wanted) const {
  // Even spread: distribution cells sized so there are about as many cells as wanted
  // features; take every cell's best corner, then every cell's second best, and so on.
  const double area = static_cast<double>(level.cols - 2 * kEdge) * (level.rows - 2 * kEdge);
  const int cell = std::max(8, static_cast<int>(std::sqrt(area / wanted)));
  const int cols = (level.cols + cell - 1) / cell;
  const int rows = (level.rows + cell - 1) / cell;
  // The candidates bucketed by cell in one array (a counting sort), each cell's strongest first.
  // They are sorted as 64-bit keys in the order "stronger" (below) defines: the response
  // (non-negative, so its float bits order as its values do) descending, then y, then x
  // ascending (FAST corners sit on whole pixels); each key carries its candidate's index.
  auto cell_of = [&](const cv::KeyPoint& k) {
    return static_cast<int>(k.pt.y) / cell * cols + static_cast<int>(k.pt.x) / cell;
  };
  struct Ranked {
    uint64_t key;
    int index;
    bool operator<(const Ranked& other) const { return key < other.key; }
  };
  auto ranked = [&](int index) {
    const cv::KeyPoint& k = candidates[index];
    UAVRECON_CHECK(k.response >= 0 && !std::signbit(k.response) && k.pt.x >= 0 && k.pt.x < 65536 && k.pt.y >= 0 && k.pt.y < 65536 &&
                   k.pt.x == std::floor(k.pt.x) && k.pt.y == std::floor(k.pt.y));
    const uint64_t weaker = 0xffffffffu - std::bit_cast<uint32_t>(k.response);
    return Ranked{weaker << 32 | static_cast<uint64_t>(k.pt.y) << 16 | static_cast<uint64_t>(k.pt.x), index};
  };
  std::vector<int> start(cols * rows + 1, 0);
  for (const auto& k : candidates) ++start[cell_of(k) + 1];
  for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<Ranked> by_cell(candidates.size());
  {
    std::vector<int> next(start.begin(), start.end() - 1);
    for (int i = 0; i < static_cast<int>(candidates.size()); ++i) by_cell[next[cell_of(candidates[i])]++] = ranked(i);
  }
  int max_rank = 0;
  for (int c = 0; c < cols * rows; ++c) {
    std::sort(by_cell.begin() + start[c], by_cell.begin() + start[c + 1]);
    max_rank = std::max(max_rank, start[c + 1] - start[c]);
  }
  // Every cell's best, then every cell's second best, ...; the last round keeps its strongest
  // (stronger: a higher response, then a lower y, then a lower x).
  std::vector<cv::KeyPoint> kept;
  std::vector<Ranked> round;
  kept.reserve(wanted);
  for (int rank = 0; rank < max_rank && static_cast<int>(kept.size()) < wanted; ++rank) {
    round.clear();
    for (int c = 0; c < cols * rows; ++c) {
      if (rank < start[c + 1] - start[c]) round.push_back(by_cell[start[c] + rank]);
    }
    const int room = wanted - static_cast<int>(kept.size());
    if (static_cast<int>(round.size()) > room) {
      std::sort(round.begin(), round.end());
      round.resize(room);
    }
    for (const Ranked& r : round) kept.push_back(candidates[r.index]);
  }
  return kept;
}

void OrbExtractor::Describe(int l, const cv::Mat& level, const std::vector<cv::KeyPoint>& kept, double ratio_x,
                            double ratio_y, std::vector<cv::KeyPoint>* keypoints,
                            std::vector<Descriptor>* descriptors) const {
  // Orientation by the intensity centroid of a circular patch (ORB, Rublee et al.).
  // The tests read the smoothed level (cv::GaussianBlur's bytes) only within kPatternRadius
  // of a keypoint: each row is smoothed over the hull of the patches that cross it.
  const cv::Mat blurred = BlurForDescriptors(level, PatchSpans(level.size(), kept));
  alignas(16) int32_t offsets[2 * 256];
  const double scale = scales_.scale[l];
  for (const auto& k : kept) {
    const int cx = static_cast<int>(std::lround(k.pt.x));
    const int cy = static_cast<int>(std::lround(k.pt.y));
    const IntensityCentroid::Moments m = centroid_.Of(level, cx, cy);
    double angle_deg = std::atan2(static_cast<double>(m.m01), static_cast<double>(m.m10)) * 180.0 / M_PI;
    if (angle_deg < 0) angle_deg += 360.0;
    // Steered BRIEF on the smoothed level, with the pattern rotated in advance per degree.
    const int bin = static_cast<int>(std::lround(angle_deg)) % 360;
    const std::array<int8_t, 4>* rotated = &rotated_patterns_[bin * 256];
    // Branch-free: the comparisons are coin flips, and a branch per bit mispredicted half
    // the time (80% of this function's time before).
    Descriptor desc{0, 0, 0, 0};
    const uint8_t* bc = blurred.ptr<uint8_t>(cy) + cx;
    PatternOffsets(rotated, static_cast<int>(blurred.step1()), offsets);
    // Bit b of a word is test word * 64 + b; the tests are taken from the last down, each
    // shifted in at the bottom by doubling the word, unrolled by 16: 7 instructions a test,
    // where a variable shift per bit and the loop's own count took 10.
    for (int word = 0; word < 4; ++word) {
      uint64_t bits = 0;
      const int32_t* o = offsets + 2 * (word * 64 + 63);
#pragma GCC unroll 16
      for (int bit = 63; bit >= 0; --bit, o -= 2) bits = bits * 2 + static_cast<uint64_t>(bc[o[0]] < bc[o[1]]);
      desc[word] = bits;
    }
    cv::KeyPoint out_kp = k;
    // cv::resize aligns pixel areas: level pixel x covers level-0 [x s, (x + 1) s).
    out_kp.pt = cv::Point2f(static_cast<float>((k.pt.x + 0.5) * ratio_x - 0.5),
                            static_cast<float>((k.pt.y + 0.5) * ratio_y - 0.5));
    out_kp.octave = l;
    out_kp.angle = static_cast<float>(angle_deg);
    out_kp.size = static_cast<float>(31.0 * scale);
    keypoints->push_back(out_kp);
    descriptors->push_back(desc);
  }
}

}  // namespace uavrecon::slam
