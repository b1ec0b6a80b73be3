// FastScores' score and corner-mask kernels (fast_corners.h) written once over a lane type: SSE2's 16 bytes
// (fast_corners.cc) and AVX2's 32 (fast_corners_avx2.cc, the one file built with -mavx2,
// called only when the CPU has AVX2). Integer operations only, so every kernel gives the
// scalar score's bits.
//
// Include only from those two files. Everything here has internal linkage (an unnamed
// namespace) and the header includes nothing with inline code but the intrinsics: a function
// compiled with -mavx2 that had external linkage could be the copy the linker keeps for every
// caller, and crash a CPU without AVX2.
#ifndef UAVRECON_SIM_SLAM_FAST_CORNERS_LANES_H_
#define UAVRECON_SIM_SLAM_FAST_CORNERS_LANES_H_

#include <stdint.h>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace uavrecon::slam {
namespace {  // internal linkage on purpose: see above

constexpr int kLaneCircle = 16;  // pixels on the circle of radius 3, in OpenCV's order

#if defined(__SSE2__)
struct Sse2Bytes {
  using V = __m128i;
  static constexpr int kLanes = 16;
  static V Load(const uint8_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }
  static void Store(uint8_t* p, V v) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v); }
  static V Set(int x) { return _mm_set1_epi8(static_cast<char>(x)); }
  static V Zero() { return _mm_setzero_si128(); }
  static V SubSat(V a, V b) { return _mm_subs_epu8(a, b); }
  static V Min(V a, V b) { return _mm_min_epu8(a, b); }
  static V Max(V a, V b) { return _mm_max_epu8(a, b); }
  static V And(V a, V b) { return _mm_and_si128(a, b); }
  static V Equal(V a, V b) { return _mm_cmpeq_epi8(a, b); }
  static bool AllSet(V mask) { return _mm_movemask_epi8(mask) == 0xffff; }
  static uint32_t Bits(V mask) { return static_cast<uint32_t>(_mm_movemask_epi8(mask)); }
};
#endif

#if defined(__AVX2__)
struct Avx2Bytes {
  using V = __m256i;
  static constexpr int kLanes = 32;
  static V Load(const uint8_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
  static void Store(uint8_t* p, V v) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
  static V Set(int x) { return _mm256_set1_epi8(static_cast<char>(x)); }
  static V Zero() { return _mm256_setzero_si256(); }
  static V SubSat(V a, V b) { return _mm256_subs_epu8(a, b); }
  static V Min(V a, V b) { return _mm256_min_epu8(a, b); }
  static V Max(V a, V b) { return _mm256_max_epu8(a, b); }
  static V And(V a, V b) { return _mm256_and_si256(a, b); }
  static V Equal(V a, V b) { return _mm256_cmpeq_epi8(a, b); }
  static bool AllSet(V mask) { return _mm256_movemask_epi8(mask) == -1; }
  static uint32_t Bits(V mask) { return static_cast<uint32_t>(_mm256_movemask_epi8(mask)); }
};
#endif

// max over the 16 arcs of 9 of the arc's minimum, per lane. The arcs from k and k + 1 (k even)
// share the 8 pixels k + 1 .. k + 8, whose minimum m comes from minima of 2 and 4 at odd
// starts only; and min(m, d[k]) max min(m, d[k + 9]) = min(m, max(d[k], d[k + 9])), exactly.
// So 48 min/max operations per sign where every arc on its own took 80 (OpenCV's
// cornerScore<16> shares the middles the same way).
template <class L>
typename L::V BestArcMinimum(const typename L::V (&d)[kLaneCircle]) {
  using V = typename L::V;
  constexpr int kHalf = kLaneCircle / 2;
  V m2[kHalf], m4[kHalf];  // index j: the run from odd start 2 j + 1
  for (int j = 0; j < kHalf; ++j) m2[j] = L::Min(d[2 * j + 1], d[(2 * j + 2) % kLaneCircle]);
  for (int j = 0; j < kHalf; ++j) m4[j] = L::Min(m2[j], m2[(j + 1) % kHalf]);
  V best = L::Zero();
  for (int j = 0; j < kHalf; ++j) {
    const V m8 = L::Min(m4[j], m4[(j + 2) % kHalf]);  // pixels 2 j + 1 .. 2 j + 8
    const V ends = L::Max(d[2 * j], d[(2 * j + 9) % kLaneCircle]);
    best = L::Max(best, L::Min(m8, ends));
  }
  return best;
}

// The stored scores (FastScores) of the L::kLanes pixels from `p`, written to `out`.
template <class L>
void ScoreLanes(const uint8_t* p, const int* steps, typename L::V min_threshold, uint8_t* out) {
  using V = typename L::V;
  const V v = L::Load(p);
  // Any arc of 9 holds two neighbouring compass points (0, 4, 8, 12): a corner at the lowest
  // threshold has both beyond it on one side. Many blocks stop here.
  const V c0 = L::Load(p + steps[0]), c4 = L::Load(p + steps[4]);
  const V c8 = L::Load(p + steps[8]), c12 = L::Load(p + steps[12]);
  auto pair_min = [&](V a, V b) {
    const V dark = L::Min(L::SubSat(v, a), L::SubSat(v, b));
    const V bright = L::Min(L::SubSat(a, v), L::SubSat(b, v));
    return L::Max(dark, bright);
  };
  const V quick = L::Max(L::Max(pair_min(c0, c4), pair_min(c4, c8)), L::Max(pair_min(c8, c12), pair_min(c12, c0)));
  // A corner at t needs differences of t + 1: quick > min_threshold somewhere.
  const V zero = L::Zero();
  if (L::AllSet(L::Equal(L::SubSat(quick, min_threshold), zero))) {
    L::Store(out, zero);
    return;
  }
  V darker[kLaneCircle], brighter[kLaneCircle];
  for (int k = 0; k < kLaneCircle; ++k) {
    const V x = L::Load(p + steps[k]);
    darker[k] = L::SubSat(v, x);
    brighter[k] = L::SubSat(x, v);
  }
  const V best = L::Max(BestArcMinimum<L>(darker), BestArcMinimum<L>(brighter));
  const V score = L::SubSat(best, L::Set(1));
  const V kept = L::Equal(L::Max(score, min_threshold), score);  // score >= min_threshold
  L::Store(out, L::And(score, kept));
}

// Scores the whole groups of L::kLanes pixels of a row of `width` from `pixels` into `out`;
// returns the first x left over.
template <class L>
int ScoreRowLanes(const uint8_t* pixels, const int* steps, int width, int min_threshold, uint8_t* out) {
  const typename L::V threshold = L::Set(min_threshold);
  int x = 0;
  for (; x + L::kLanes <= width; x += L::kLanes) ScoreLanes<L>(pixels + x, steps, threshold, out + x);
  return x;
}

// AppendCorners' tests on blocks of L::kLanes columns of a score row: for the block from
// column x0 + b * kLanes, bit i of candidates[b] says the score reaches `threshold`, and with
// `neighbours` bit i of beats[b] says it exceeds all 8 neighbours (else beats[b] is 0). Blocks
// [0, ceil((x1 - x0) / kLanes)); the last may run past x1 (its extra bits mean nothing), and
// loads reach kLanes columns past x1 and one before x0 in all three rows.
template <class L>
void CornerMasksRowLanes(const uint8_t* row, const uint8_t* above, const uint8_t* below, int x0, int x1,
                         int threshold, bool neighbours, uint32_t* candidates, uint32_t* beats) {
  using V = typename L::V;
  const V t = L::Set(threshold);
  for (int x = x0, b = 0; x < x1; x += L::kLanes, ++b) {
    const V s = L::Load(row + x);
    candidates[b] = L::Bits(L::Equal(L::Max(s, t), s));
    beats[b] = 0;
    if (candidates[b] == 0 || !neighbours) continue;
    V n = L::Max(L::Load(row + x - 1), L::Load(row + x + 1));
    n = L::Max(n, L::Max(L::Max(L::Load(above + x - 1), L::Load(above + x)), L::Load(above + x + 1)));
    n = L::Max(n, L::Max(L::Max(L::Load(below + x - 1), L::Load(below + x)), L::Load(below + x + 1)));
    beats[b] = ~L::Bits(L::Equal(L::Max(n, s), n));  // not (a neighbour >= s)
  }
}

}  // namespace
}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_FAST_CORNERS_LANES_H_
