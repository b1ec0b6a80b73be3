#include "sim/slam/stereo_matcher.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace uavrecon::slam {
namespace {

constexpr int kPatchHalf = 5;   // 11x11 SAD window
constexpr int kSearchHalf = 5;  // +-5 px on the level around the descriptor match
// Between ORB-SLAM's high and low descriptor thresholds.
constexpr int kStereoDescriptorDistance = (kDescriptorDistanceHigh + kDescriptorDistanceLow) / 2;

// The 11x11 patch of an image centred on (x, y), loaded once for the whole SAD search
// (issue 20): with SSE2 each row's 11 bytes in a 16-byte register, the 5 bytes past the
// patch masked to 0. `valid` is false without SSE2 and near the right border, where the
// load would leave the row; PatchSad then runs its scalar loop.
struct PatchRows {
#if defined(__SSE2__)
  __m128i rows[2 * kPatchHalf + 1];
#endif
  bool valid = false;
};

#if defined(__SSE2__)
__m128i PatchRowMask() { return _mm_setr_epi8(-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 0, 0, 0, 0, 0); }
#endif

PatchRows LoadPatchRows(const cv::Mat& a, int ax, int ay) {
  PatchRows p;
#if defined(__SSE2__)
  static_assert(kPatchHalf == 5, "the SSE2 path assumes an 11-pixel row");
  p.valid = ax + kPatchHalf + 6 <= a.cols;
  if (!p.valid) return p;
  for (int dy = -kPatchHalf; dy <= kPatchHalf; ++dy) {
    const auto* pa = reinterpret_cast<const __m128i*>(a.ptr<uint8_t>(ay + dy) + ax - kPatchHalf);
    p.rows[dy + kPatchHalf] = _mm_and_si128(_mm_loadu_si128(pa), PatchRowMask());
  }
#endif
  return p;
}

// SAD of the 11x11 patches of `a` at (ax, ay), whose rows `a_rows` holds (LoadPatchRows), and
// of `b` at (bx, by). Integer sums, so both paths give the same value.
int PatchSad(const cv::Mat& a, int ax, int ay, const PatchRows& a_rows, const cv::Mat& b, int bx, int by) {
#if defined(__SSE2__)
  if (a_rows.valid && bx + kPatchHalf + 6 <= b.cols) {
    __m128i sum = _mm_setzero_si128();
    for (int dy = -kPatchHalf; dy <= kPatchHalf; ++dy) {
      const auto* pb = reinterpret_cast<const __m128i*>(b.ptr<uint8_t>(by + dy) + bx - kPatchHalf);
      const __m128i rb = _mm_and_si128(_mm_loadu_si128(pb), PatchRowMask());
      sum = _mm_add_epi64(sum, _mm_sad_epu8(a_rows.rows[dy + kPatchHalf], rb));
    }
    return _mm_cvtsi128_si32(sum) + _mm_cvtsi128_si32(_mm_unpackhi_epi64(sum, sum));
  }
#endif
  int sad = 0;
  for (int dy = -kPatchHalf; dy <= kPatchHalf; ++dy) {
    const uint8_t* ra = a.ptr<uint8_t>(ay + dy) + ax;
    const uint8_t* rb = b.ptr<uint8_t>(by + dy) + bx;
    for (int dx = -kPatchHalf; dx <= kPatchHalf; ++dx) sad += std::abs(ra[dx] - rb[dx]);
  }
  return sad;
}

}  // namespace

StereoMatches MatchStereo(const OrbFeatures& left, const OrbFeatures& right,
                          const PyramidScales& scales, const StereoCameraModel& camera) {
  const int n = static_cast<int>(left.keypoints.size());
  StereoMatches out;
  out.u_right.assign(n, -1.0);
  out.depth_m.assign(n, -1.0);
  const int rows = camera.height_px;
  if (n == 0 || rows <= 0) return out;

  // Right keypoints indexed by every image row their band covers, ascending in each row: row
  // y's are by_row[row_begin[y] .. row_begin[y + 1]). One array counted first, not a vector
  // per row grown by push_back (issue 20).
  const int right_count = static_cast<int>(right.keypoints.size());
  std::vector<std::pair<int, int>> bands(right_count);  // rows [lo, hi] of each right keypoint
  std::vector<int> row_begin(rows + 1, 0);
  for (int j = 0; j < right_count; ++j) {
    const auto& k = right.keypoints[j];
    const double r = 2.0 * scales.scale[k.octave];
    const int lo = std::max(0, static_cast<int>(std::floor(k.pt.y - r)));
    const int hi = std::min(rows - 1, static_cast<int>(std::ceil(k.pt.y + r)));
    bands[j] = {lo, hi};
    for (int y = lo; y <= hi; ++y) ++row_begin[y + 1];
  }
  for (int y = 0; y < rows; ++y) row_begin[y + 1] += row_begin[y];
  std::vector<int> by_row(row_begin[rows]);
  std::vector<int> row_next(row_begin.begin(), row_begin.end() - 1);
  for (int j = 0; j < right_count; ++j) {
    for (int y = bands[j].first; y <= bands[j].second; ++y) by_row[row_next[y]++] = j;
  }
  const double min_disparity = 0.0;
  const double max_disparity = camera.fx_px;  // depth >= baseline (ORB-SLAM2's minZ)

  std::vector<std::pair<int, int>> sad_of_left;  // (sad, left index)
  std::vector<int> sad_buffer;
  for (int i = 0; i < n; ++i) {
    const auto& kl = left.keypoints[i];
    const int row = static_cast<int>(std::lround(kl.pt.y));
    if (row < 0 || row >= rows) continue;
    const double ul = kl.pt.x;
    int best_distance = kStereoDescriptorDistance + 1, best_j = -1;
    for (int b = row_begin[row]; b < row_begin[row + 1]; ++b) {
      const int j = by_row[b];
      const auto& kr = right.keypoints[j];
      if (kr.octave < kl.octave - 1 || kr.octave > kl.octave + 1) continue;
      const double ur = kr.pt.x;
      if (ur < ul - max_disparity || ur > ul - min_disparity) continue;
      const int d = HammingDistance(left.descriptors[i], right.descriptors[j]);
      if (d < best_distance) {
        best_distance = d;
        best_j = j;
      }
    }
    if (best_j < 0) continue;

    // Sub-pixel refinement by SAD. ORB-SLAM2 correlates on the keypoint's level; we correlate
    // on the full-resolution image (search window scaled by the level), which measured 2-4x
    // more precise disparities for keypoints of the coarse levels on our images.
    const cv::Mat& il = left.pyramid[0];
    const cv::Mat& ir = right.pyramid[0];
    const int search_half = static_cast<int>(std::ceil(kSearchHalf * scales.scale[kl.octave]));
    const int xl = static_cast<int>(std::lround(ul));
    const int yl = static_cast<int>(std::lround(kl.pt.y));
    // Keep the keypoint's sub-pixel offset: the match is for pixel xl, shifted back below.
    const double offset = ul - xl;
    const int xr0 = static_cast<int>(std::lround(right.keypoints[best_j].pt.x - offset));
    if (yl - kPatchHalf < 0 || yl + kPatchHalf >= il.rows || xl - kPatchHalf < 0 ||
        xl + kPatchHalf >= il.cols) {
      continue;
    }
    if (xr0 - search_half - kPatchHalf - 1 < 0 || xr0 + search_half + kPatchHalf + 1 >= ir.cols) {
      continue;
    }
    std::vector<int>& sads = sad_buffer;
    sads.assign(2 * search_half + 1, 0);
    int best_sad = 1 << 30, best_inc = 0;
    const PatchRows left_rows = LoadPatchRows(il, xl, yl);
    for (int inc = -search_half; inc <= search_half; ++inc) {
      const int s = PatchSad(il, xl, yl, left_rows, ir, xr0 + inc, yl);
      sads[inc + search_half] = s;
      if (s < best_sad) {
        best_sad = s;
        best_inc = inc;
      }
    }
    if (best_inc == -search_half || best_inc == search_half) continue;
    const double s1 = sads[best_inc + search_half - 1], s2 = sads[best_inc + search_half],
                 s3 = sads[best_inc + search_half + 1];
    const double denominator = 2.0 * (s1 + s3 - 2.0 * s2);
    if (denominator <= 0) continue;
    const double delta = (s1 - s3) / denominator;
    if (delta < -1.0 || delta > 1.0) continue;
    const double ur = xr0 + best_inc + delta + offset;
    const double disparity = ul - ur;
    if (disparity <= 0.0 || disparity >= max_disparity) continue;
    out.u_right[i] = ur;
    out.depth_m[i] = camera.bf() / disparity;
    sad_of_left.push_back({best_sad, i});
  }

  // Reject correlations far worse than the typical one.
  if (!sad_of_left.empty()) {
    std::vector<int> sads;
    for (const auto& p : sad_of_left) sads.push_back(p.first);
    std::nth_element(sads.begin(), sads.begin() + sads.size() / 2, sads.end());
    const double limit = 1.5 * 1.4 * sads[sads.size() / 2];
    for (const auto& [sad, i] : sad_of_left) {
      if (sad > limit) {
        out.u_right[i] = -1.0;
        out.depth_m[i] = -1.0;
      } else {
        ++out.num_matched;
      }
    }
  }
  return out;
}

}  // namespace uavrecon::slam
