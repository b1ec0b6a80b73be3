// StereoBM's block matching with AVX2 (block_matcher.h says what it reproduces and why). This
// file alone is built with -mavx2 (sim/dense/CMakeLists.txt), and MatchBlocks calls it only
// when the CPU has AVX2. It includes no header with inline code but the intrinsics, and every
// helper has internal linkage: a function compiled with -mavx2 that had external linkage could
// be the copy the linker keeps for every caller, and crash a CPU without AVX2.
//
// The arithmetic is OpenCV 4.6's (modules/calib3d/src/stereobm.cpp: prefilterXSobel and
// findStereoCorrespondenceBM_SIMD); the order of the work is ours:
// - The sums are exact integers, so any order gives them. OpenCV walks each column over a
//   stripe of rows and keeps the window's per-pixel differences in a ring of 12 columns
//   (130 KiB at 64 disparities); we recompute the difference leaving the window instead (a
//   load, a subtraction and an absolute value per 16 disparities) and walk bands of
//   kBlockMatchBandRows rows, so the running column sums stay in the first-level cache.
// - 16 disparities per vector, the window's sum of every disparity held in registers.
// - Ties: OpenCV's lanes keep the first (lowest index d, the largest disparity) of equal
//   minima and its reduction takes the lowest index among them; we take the lowest set bit of
//   the equal lanes, the same d.
#include "sim/dense/block_matcher_kernels.h"

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace uavrecon::dense::internal {

#if defined(__AVX2__)
namespace {  // internal linkage on purpose: see above

inline int AbsInt(int v) { return v < 0 ? -v : v; }

// StereoBM's x-Sobel response, clamped to [-cap, cap] and offset by cap, for pixel x of a row
// with the rows above and below it.
inline uint8_t SobelPixel(const uint8_t* up, const uint8_t* row, const uint8_t* down, int x, int cap) {
  const int d = (up[x + 1] - up[x - 1]) + 2 * (row[x + 1] - row[x - 1]) + (down[x + 1] - down[x - 1]);
  return static_cast<uint8_t>(d < -cap ? 0 : d > cap ? 2 * cap : d + cap);
}

inline __m256i LoadBytes(const uint8_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }

// |a - b| per unsigned byte lane.
inline __m256i AbsDiffBytes(__m256i a, __m256i b) { return _mm256_or_si256(_mm256_subs_epu8(a, b), _mm256_subs_epu8(b, a)); }

inline __m256i Expand16(const uint8_t* p) {
  return _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
}

// 16 responses from pixel x on, as int16 lanes: max(min(d + cap, 2 cap), 0), OpenCV's SIMD form.
inline __m256i SobelLanes(const uint8_t* up, const uint8_t* row, const uint8_t* down, int x, __m256i cap,
                          __m256i cap2) {
  const __m256i a = _mm256_sub_epi16(Expand16(up + x + 1), Expand16(up + x - 1));
  const __m256i b = _mm256_sub_epi16(Expand16(row + x + 1), Expand16(row + x - 1));
  const __m256i c = _mm256_sub_epi16(Expand16(down + x + 1), Expand16(down + x - 1));
  const __m256i sum = _mm256_add_epi16(_mm256_add_epi16(a, _mm256_add_epi16(b, b)), _mm256_add_epi16(c, cap));
  return _mm256_max_epi16(_mm256_min_epi16(sum, cap2), _mm256_setzero_si256());
}

void PrefilterRow(const uint8_t* up, const uint8_t* row, const uint8_t* down, int width, int cap, uint8_t* out) {
  out[0] = static_cast<uint8_t>(cap);
  out[width - 1] = static_cast<uint8_t>(cap);
  const __m256i cap_lanes = _mm256_set1_epi16(static_cast<int16_t>(cap));
  const __m256i cap2_lanes = _mm256_set1_epi16(static_cast<int16_t>(2 * cap));
  int x = 1;
  for (; x + 32 <= width - 1; x += 32) {  // loads reach x + 32 + 15 - 16 = x + 31 + 1 <= width - 1
    const __m256i low = SobelLanes(up, row, down, x, cap_lanes, cap2_lanes);
    const __m256i high = SobelLanes(up, row, down, x + 16, cap_lanes, cap2_lanes);
    const __m256i packed = _mm256_permute4x64_epi64(_mm256_packus_epi16(low, high), 0xD8);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + x), packed);
  }
  for (; x < width - 1; ++x) out[x] = SobelPixel(up, row, down, x, cap);
}

// prefilterXSobel: rows pair up as OpenCV's loop takes them (the row above the first is the
// second, the row below the last of an even count is the one above it); with an odd count the
// last row, and the first and last column, are `cap`.
void Prefilter(const uint8_t* image, ptrdiff_t step, int width, int height, int cap, uint8_t* out) {
  for (int y = 0; y < height; ++y) {
    uint8_t* out_row = out + static_cast<ptrdiff_t>(y) * width;
    if ((height & 1) != 0 && y == height - 1) {
      for (int x = 0; x < width; ++x) out_row[x] = static_cast<uint8_t>(cap);
      continue;
    }
    const int up = y > 0 ? y - 1 : 1, down = y + 1 < height ? y + 1 : y - 1;
    PrefilterRow(image + up * step, image + y * step, image + down * step, width, cap, out_row);
  }
}

// Lanes with 0xffff at index 64 + {-1, 0, 1}: loaded from index 64 - d, the lanes of d and its
// two neighbours. Constant-initialised (no start-up code).
struct NeighbourMask {
  constexpr NeighbourMask() : lanes() { lanes[63] = lanes[64] = lanes[65] = 0xffff; }
  alignas(32) uint16_t lanes[160];
};
constexpr NeighbourMask kNeighbourMask;

inline int ReduceMinU16(__m256i v) {
  const __m128i m = _mm_min_epu16(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
  return _mm_cvtsi128_si32(_mm_minpos_epu16(m)) & 0xffff;
}

struct Band {
  const BlockMatchJob* job;
  int half;          // block_size / 2
  int row_begin;     // first image row of the band's column sums (first output row - half)
  int rows;          // rows of column sums: output rows + block_size - 1
};

// The lowest index d whose lane in `sad` equals `minimum` (one exists).
template <int G>
inline int FirstLaneEqualTo(const __m256i (&sad)[G], int minimum) {
  const __m256i minimum_lanes = _mm256_set1_epi16(static_cast<int16_t>(minimum));
  uint64_t bits[2] = {0, 0};  // two bits per lane (movemask of 16-bit lanes), 32 lanes each
  for (int g = 0; g < G; ++g) {
    const auto mask = static_cast<uint32_t>(_mm256_movemask_epi8(_mm256_cmpeq_epi16(sad[g], minimum_lanes)));
    bits[g / 2] |= static_cast<uint64_t>(mask) << (32 * (g % 2));
  }
  // A lane sets both its bits, so a word with any lane set has its lowest set bit below 63;
  // bit 63 added to each keeps ctz defined and says "none" (63) for an empty word.
  constexpr uint64_t kNone = uint64_t{1} << 63;
  const int low = __builtin_ctzll(bits[0] | kNone), high = __builtin_ctzll(bits[1] | kNone);
  return (low < 63 ? low : 64 + high) / 2;
}

// StereoBM's decision for one pixel from its window's sums `sad` of the G * 16 disparities
// (index d: disparity G * 16 - 1 - d) and texture sum `texture`, in StereoBM's order: the
// texture test, the uniqueness test, the sub-pixel fit. (A branch-free form that computed all
// three for every pixel and selected the result was slower: 4.12 against 3.65 ms a pair.)
// Inlined, so that the sums stay in registers.
template <int G>
__attribute__((always_inline)) inline int16_t Decide(const __m256i (&sad)[G], int texture, const BlockMatchJob& job) {
  constexpr int kTop = G * 16 - 1;
  if (texture < job.texture_threshold) return kBlockMatchFiltered;
  __m256i lowest = sad[0];
  for (int g = 1; g < G; ++g) lowest = _mm256_min_epu16(lowest, sad[g]);
  const int minimum = ReduceMinU16(lowest);
  const int first = FirstLaneEqualTo<G>(sad, minimum);
  const int best = first < kTop ? first : kTop;  // always `first`: a lane holds the minimum
  if (job.uniqueness_ratio_percent > 0) {
    // Filtered if a disparity other than the best and its two neighbours costs at most thresh.
    const int thresh = minimum + minimum * job.uniqueness_ratio_percent / 100;
    const uint16_t* neighbours = kNeighbourMask.lanes + 64 - best;
    __m256i others = _mm256_set1_epi16(-1);
    for (int g = 0; g < G; ++g) {
      const __m256i mask = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(neighbours + 16 * g));
      others = _mm256_min_epu16(others, _mm256_or_si256(sad[g], mask));
    }
    if (ReduceMinU16(others) <= thresh) return kBlockMatchFiltered;
  }
  // The parabola through the best and its neighbours (none at either end of the range):
  // OpenCV's (p - n) * 256 / denominator, truncated toward zero. The quotient lies in
  // [-128, 128] (the best is the minimum, so the denominator is at least 2 |p - n|), and a
  // double division truncates to the same integer: a quotient that is not an integer is at
  // least 1 / denominator (> 1e-5) from one, far above the division's rounding error.
  alignas(32) uint16_t costs[G * 16];
  for (int g = 0; g < G; ++g) _mm256_store_si256(reinterpret_cast<__m256i*>(costs + 16 * g), sad[g]);
  const bool inner = best > 0 && best < kTop;
  const int p = costs[inner ? best + 1 : best], n = costs[inner ? best - 1 : best];
  const int denominator = p + n - 2 * costs[best] + AbsInt(p - n);
  const int fraction = denominator != 0
                           ? static_cast<int>(static_cast<double>((p - n) * 256) / static_cast<double>(denominator))
                           : 0;
  return static_cast<int16_t>(((kTop - best) * 256 + fraction + 15) >> 4);
}

// One column's pass down the band: the column sums take column `add` (and lose column `sub`
// when kSubtract); with kDecide, the window sums slide down the rows and each output pixel of
// output column `add - half` is decided.
template <int G, bool kSubtract, bool kDecide>
void ColumnPass(const Band& band, int add, int sub) {
  const BlockMatchJob& job = *band.job;
  constexpr int kDisparities = G * 16;
  const int block = 2 * band.half + 1, cap = job.prefilter_cap;
  const ptrdiff_t width = job.width;
  __m256i sad[G];
  for (int g = 0; g < G; ++g) sad[g] = _mm256_setzero_si256();
  int texture = 0;
  for (int i = 0; i < band.rows; ++i) {
    const ptrdiff_t row_offset = static_cast<ptrdiff_t>(band.row_begin + i) * width;
    const uint8_t* left = job.filtered_left + row_offset;
    const uint8_t* right = job.filtered_right + row_offset;
    uint16_t* sums = job.column_sums + static_cast<ptrdiff_t>(i) * kDisparities;
    const __m256i add_lanes = _mm256_set1_epi16(left[add]);
    const __m256i add_bytes = _mm256_set1_epi8(static_cast<char>(left[add]));
    const uint8_t* add_right = right + add - (kDisparities - 1);
    __m256i sub_lanes = _mm256_setzero_si256(), sub_bytes = _mm256_setzero_si256();
    const uint8_t* sub_right = right;
    if (kSubtract) {
      sub_lanes = _mm256_set1_epi16(left[sub]);
      sub_bytes = _mm256_set1_epi8(static_cast<char>(left[sub]));
      sub_right = right + sub - (kDisparities - 1);
    }
    __m256i column[G];
    // Two groups (32 disparities) at a time in bytes: the prefiltered values lie in
    // [0, 2 cap] (cap <= 31), so each |difference| fits a byte, and the entering one less
    // the leaving one a signed byte, widened once to be added.
    int g = 0;
    for (; g + 2 <= G; g += 2) {
      const __m256i entering = AbsDiffBytes(add_bytes, LoadBytes(add_right + 16 * g));
      const __m256i change = kSubtract ? _mm256_sub_epi8(entering, AbsDiffBytes(sub_bytes, LoadBytes(sub_right + 16 * g)))
                                       : entering;
      const __m256i low = _mm256_cvtepi8_epi16(_mm256_castsi256_si128(change));
      const __m256i high = _mm256_cvtepi8_epi16(_mm256_extracti128_si256(change, 1));
      column[g] = _mm256_add_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(sums + 16 * g)), low);
      column[g + 1] = _mm256_add_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(sums + 16 * g + 16)), high);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(sums + 16 * g), column[g]);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(sums + 16 * g + 16), column[g + 1]);
    }
    for (; g < G; ++g) {  // an odd last group: 16 disparities in 16-bit lanes
      __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(sums + 16 * g));
      v = _mm256_add_epi16(v, _mm256_abs_epi16(_mm256_sub_epi16(add_lanes, Expand16(add_right + 16 * g))));
      if (kSubtract) {
        v = _mm256_sub_epi16(v, _mm256_abs_epi16(_mm256_sub_epi16(sub_lanes, Expand16(sub_right + 16 * g))));
      }
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(sums + 16 * g), v);
      column[g] = v;
    }
    int32_t& texture_row = job.texture_sums[i];
    texture_row += AbsInt(left[add] - cap) - (kSubtract ? AbsInt(left[sub] - cap) : 0);
    if (!kDecide) continue;
    for (int g = 0; g < G; ++g) sad[g] = _mm256_add_epi16(sad[g], column[g]);
    texture += texture_row;
    if (i < block - 1) continue;
    const int y = band.row_begin + i - band.half;
    job.disparity[y * job.disparity_step + add - band.half] = Decide<G>(sad, texture, job);
    const uint16_t* leaving = job.column_sums + static_cast<ptrdiff_t>(i - block + 1) * kDisparities;
    for (int g = 0; g < G; ++g) {
      sad[g] = _mm256_sub_epi16(sad[g], _mm256_loadu_si256(reinterpret_cast<const __m256i*>(leaving + 16 * g)));
    }
    texture -= job.texture_sums[i - block + 1];
  }
}

// Output rows [y_begin, y_end), columns [x_begin, x_end) of the valid region.
template <int G>
void MatchBand(const BlockMatchJob& job, int y_begin, int y_end, int x_begin, int x_end) {
  const int half = job.block_size / 2;
  const Band band{&job, half, y_begin - half, y_end - y_begin + 2 * half};
  for (int i = 0; i < band.rows * G * 16; ++i) job.column_sums[i] = 0;
  for (int i = 0; i < band.rows; ++i) job.texture_sums[i] = 0;
  for (int x = x_begin - half; x < x_begin + half; ++x) ColumnPass<G, false, false>(band, x, 0);
  ColumnPass<G, false, true>(band, x_begin + half, 0);
  for (int x = x_begin + 1; x < x_end; ++x) ColumnPass<G, true, true>(band, x + half, x - half - 1);
}

template <int G>
void MatchValidRegion(const BlockMatchJob& job, int y_begin, int y_end, int x_begin, int x_end) {
  for (int y = y_begin; y < y_end; y += kBlockMatchBandRows) {
    MatchBand<G>(job, y, y + kBlockMatchBandRows < y_end ? y + kBlockMatchBandRows : y_end, x_begin, x_end);
  }
}

}  // namespace

bool MatchBlocksAvx2(const BlockMatchJob& job) {
  Prefilter(job.left, job.left_step, job.width, job.height, job.prefilter_cap, job.filtered_left);
  Prefilter(job.right, job.right_step, job.width, job.height, job.prefilter_cap, job.filtered_right);
  // OpenCV's valid region (getValidDisparityROI): a whole block inside both images at every
  // searched disparity. Everything outside it is kBlockMatchFiltered.
  const int half = job.block_size / 2;
  const int x_begin = job.num_disparities - 1 + half, x_end = job.width - half;
  const int y_begin = half, y_end = job.height - half;
  const bool any_valid = x_begin < x_end && y_begin < y_end;
  for (int y = 0; y < job.height; ++y) {
    int16_t* row = job.disparity + y * job.disparity_step;
    const bool inside = any_valid && y >= y_begin && y < y_end;
    for (int x = 0; x < (inside ? x_begin : job.width); ++x) row[x] = kBlockMatchFiltered;
    if (inside) {
      for (int x = x_end; x < job.width; ++x) row[x] = kBlockMatchFiltered;
    }
  }
  if (!any_valid) return true;
  switch (job.num_disparities) {
    case 16: MatchValidRegion<1>(job, y_begin, y_end, x_begin, x_end); break;
    case 32: MatchValidRegion<2>(job, y_begin, y_end, x_begin, x_end); break;
    case 48: MatchValidRegion<3>(job, y_begin, y_end, x_begin, x_end); break;
    case 64: MatchValidRegion<4>(job, y_begin, y_end, x_begin, x_end); break;
    default: return false;
  }
  return true;
}

#else

bool MatchBlocksAvx2(const BlockMatchJob&) { return false; }

#endif

}  // namespace uavrecon::dense::internal
