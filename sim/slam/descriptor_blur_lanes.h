// DescriptorBlur's kernel (descriptor_blur.h) written once over a lane type: none (the scalar
// form), SSE2's eight 16-bit lanes (descriptor_blur.cc) and AVX2's sixteen
// (descriptor_blur_avx2.cc, the one file built with -mavx2, called only when the CPU has
// AVX2). Integer operations only, exact at every step, so every form gives the same bits.
//
// The arithmetic is OpenCV 4's fixed-point GaussianBlur for 8-bit images (imgproc
// smooth.simd.hpp, fixedSmoothInvoker): a horizontal pass into 8.8 fixed point, a vertical
// one into 16.16, and (v + 2^15) >> 16. Its kernel for 7 taps and sigma 2 (the Gaussian
// normalised in double, then rounded to 1/256 with error diffusion, the centre taking what is
// left) is 18 34 48 56 48 34 18. Every tap is even, so we use their halves (sum 128): a
// horizontal sum then fits a signed 16-bit lane (at most 255 * 128), and with H' = H / 2 and
// k' = k / 2, (4 sum k'H' + 2^15) >> 16 = (sum k'H' + 2^13) >> 14 exactly.
//
// Include only from those two files. Everything here has internal linkage (an unnamed
// namespace) and the header includes nothing with inline code but the intrinsics: a function
// compiled with -mavx2 that had external linkage could be the copy the linker keeps for every
// caller, and crash a CPU without AVX2.
#ifndef UAVRECON_SIM_SLAM_DESCRIPTOR_BLUR_LANES_H_
#define UAVRECON_SIM_SLAM_DESCRIPTOR_BLUR_LANES_H_

#include <stddef.h>
#include <stdint.h>

#include "sim/slam/descriptor_blur_kernels.h"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace uavrecon::slam {
namespace {  // internal linkage on purpose: see above

constexpr int kBlurRadius = 3;
// Halved taps from the outermost in: 9 17 24 28 24 17 9.
constexpr int kBlurTaps[kBlurRadius + 1] = {9, 17, 24, 28};
constexpr int kBlurShift = 14;
constexpr int kBlurRound = 1 << (kBlurShift - 1);
constexpr int kBlurRing = 8;  // kDescriptorBlurRingRows: rows y - 4 .. y + 3 (y % 8 is cheap)

// BORDER_REFLECT_101 for i at most n - 1 outside [0, n) (n > kBlurRadius).
inline int Reflect101(int i, int n) { return i < 0 ? -i : (i >= n ? 2 * n - 2 - i : i); }

// The horizontal sum of column x of `row` (`width` pixels), reflecting at both ends.
inline int16_t HorizontalSum(const uint8_t* row, int width, int x) {
  int sum = kBlurTaps[kBlurRadius] * row[x];
  for (int d = 1; d <= kBlurRadius; ++d) {
    sum += kBlurTaps[kBlurRadius - d] * (row[Reflect101(x - d, width)] + row[Reflect101(x + d, width)]);
  }
  return static_cast<int16_t>(sum);
}

// The output pixel from the horizontal sums of its 7 rows, `rows[0]` the topmost.
inline uint8_t VerticalSum(const int16_t* const* rows, int x) {
  int sum = kBlurTaps[kBlurRadius] * rows[kBlurRadius][x] + kBlurRound;
  for (int d = 1; d <= kBlurRadius; ++d) {
    sum += kBlurTaps[kBlurRadius - d] * (rows[kBlurRadius - d][x] + rows[kBlurRadius + d][x]);
  }
  return static_cast<uint8_t>(sum >> kBlurShift);
}

// The scalar form: no lanes.
struct NoLanes {
  static constexpr int kLanes = 0;
};

#if defined(__SSE2__)
struct Sse2Words {
  using V = __m128i;
  static constexpr int kLanes = 8;
  static V LoadBytes(const uint8_t* p) {
    return _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)), _mm_setzero_si128());
  }
  static V Load(const int16_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }
  static void Store(int16_t* p, V v) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v); }
  static V Set(int x) { return _mm_set1_epi16(static_cast<short>(x)); }
  // (a, b) in the low and high halves of each 32-bit lane: the coefficients of a MulAddPairs.
  static V SetPair(int a, int b) { return _mm_set1_epi32(static_cast<int>((static_cast<uint32_t>(b) << 16) | static_cast<uint32_t>(a))); }
  static V Add(V a, V b) { return _mm_add_epi16(a, b); }
  static V Mul(V a, V b) { return _mm_mullo_epi16(a, b); }
  // Per lane i, in 32 bits: c.a * a[i] + c.b * b[i], split in two vectors (lanes as unpacked).
  struct Wide {
    V lo, hi;
  };
  static Wide MulAddPairs(V a, V b, V c) {
    return {_mm_madd_epi16(_mm_unpacklo_epi16(a, b), c), _mm_madd_epi16(_mm_unpackhi_epi16(a, b), c)};
  }
  static Wide Add(Wide a, Wide b) { return {_mm_add_epi32(a.lo, b.lo), _mm_add_epi32(a.hi, b.hi)}; }
  // Each lane's sum >> kBlurShift as a byte (sums fit: at most 255 after the shift).
  static void StoreShifted(uint8_t* p, Wide w) {
    const V words = _mm_packs_epi32(_mm_srai_epi32(w.lo, kBlurShift), _mm_srai_epi32(w.hi, kBlurShift));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(p), _mm_packus_epi16(words, words));
  }
};
#endif

#if defined(__AVX2__)
struct Avx2Words {
  using V = __m256i;
  static constexpr int kLanes = 16;
  static V LoadBytes(const uint8_t* p) { return _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))); }
  static V Load(const int16_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
  static void Store(int16_t* p, V v) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
  static V Set(int x) { return _mm256_set1_epi16(static_cast<short>(x)); }
  static V SetPair(int a, int b) { return _mm256_set1_epi32(static_cast<int>((static_cast<uint32_t>(b) << 16) | static_cast<uint32_t>(a))); }
  static V Add(V a, V b) { return _mm256_add_epi16(a, b); }
  static V Mul(V a, V b) { return _mm256_mullo_epi16(a, b); }
  struct Wide {
    V lo, hi;
  };
  // Unpacking works within each 128-bit half: lo holds lanes 0-3 and 8-11, hi 4-7 and 12-15,
  // which the signed pack in StoreShifted puts back in order.
  static Wide MulAddPairs(V a, V b, V c) {
    return {_mm256_madd_epi16(_mm256_unpacklo_epi16(a, b), c), _mm256_madd_epi16(_mm256_unpackhi_epi16(a, b), c)};
  }
  static Wide Add(Wide a, Wide b) { return {_mm256_add_epi32(a.lo, b.lo), _mm256_add_epi32(a.hi, b.hi)}; }
  static void StoreShifted(uint8_t* p, Wide w) {
    const V words = _mm256_packs_epi32(_mm256_srai_epi32(w.lo, kBlurShift), _mm256_srai_epi32(w.hi, kBlurShift));
    // Bytes 0-7 | 0-7 | 8-15 | 8-15 after the pack; quarters 0 and 2 hold the row in order.
    const V bytes = _mm256_permute4x64_epi64(_mm256_packus_epi16(words, words), 0xd8);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(p), _mm256_castsi256_si128(bytes));
  }
};
#endif

// The horizontal sums of columns [begin, end) of one source row of `width` pixels into `sums`
// (indexed by column); columns away from the borders L::kLanes at a time. It may also write
// other columns of `sums` (with their own sums).
template <class L>
void HorizontalSpan(const uint8_t* row, int width, int begin, int end, int16_t* sums) {
  int x = begin;
  for (; x < end && x < kBlurRadius; ++x) sums[x] = HorizontalSum(row, width, x);
  if constexpr (L::kLanes > 0) {
    using V = typename L::V;
    const V t0 = L::Set(kBlurTaps[0]), t1 = L::Set(kBlurTaps[1]), t2 = L::Set(kBlurTaps[2]),
            t3 = L::Set(kBlurTaps[3]);
    auto block = [&](int at) {
      const uint8_t* p = row + at;
      V sum = L::Mul(t3, L::LoadBytes(p));
      sum = L::Add(sum, L::Mul(t2, L::Add(L::LoadBytes(p - 1), L::LoadBytes(p + 1))));
      sum = L::Add(sum, L::Mul(t1, L::Add(L::LoadBytes(p - 2), L::LoadBytes(p + 2))));
      sum = L::Add(sum, L::Mul(t0, L::Add(L::LoadBytes(p - 3), L::LoadBytes(p + 3))));
      L::Store(sums + at, sum);
    };
    // Blocks whose taps stay inside the row: columns [kBlurRadius, width - kBlurRadius).
    const int inner_end = end < width - kBlurRadius ? end : width - kBlurRadius;
    for (; x + L::kLanes <= inner_end; x += L::kLanes) block(x);
    // The rest before the reflected border: one more block ending there (it redoes some
    // columns, with the same sums).
    if (x < inner_end && inner_end - L::kLanes >= kBlurRadius) {
      block(inner_end - L::kLanes);
      x = inner_end;
    }
  }
  for (; x < end; ++x) sums[x] = HorizontalSum(row, width, x);
}

// Columns [begin, end) of one output row from the horizontal sums of its 7 source rows
// (`rows[0]` the topmost), which must hold those columns.
template <class L>
void VerticalSpan(const int16_t* const* rows, int begin, int end, uint8_t* out) {
  int x = begin;
  if constexpr (L::kLanes > 0) {
    using V = typename L::V;
    const V c01 = L::SetPair(kBlurTaps[0], kBlurTaps[1]), c23 = L::SetPair(kBlurTaps[2], kBlurTaps[3]),
            c45 = L::SetPair(kBlurTaps[2], kBlurTaps[1]), c6r = L::SetPair(kBlurTaps[0], kBlurRound);
    const V one = L::Set(1);
    auto block = [&](int at) {
      typename L::Wide sum = L::MulAddPairs(L::Load(rows[0] + at), L::Load(rows[1] + at), c01);
      sum = L::Add(sum, L::MulAddPairs(L::Load(rows[2] + at), L::Load(rows[3] + at), c23));
      sum = L::Add(sum, L::MulAddPairs(L::Load(rows[4] + at), L::Load(rows[5] + at), c45));
      // The last row pairs with 1 to add the rounding term.
      sum = L::Add(sum, L::MulAddPairs(L::Load(rows[6] + at), one, c6r));
      L::StoreShifted(out + at, sum);
    };
    for (; x + L::kLanes <= end; x += L::kLanes) block(x);
    // The tail: one more block ending at the span's end (it redoes some pixels).
    if (x < end && end - begin >= L::kLanes) {
      block(end - L::kLanes);
      x = end;
    }
  }
  for (; x < end; ++x) out[x] = VerticalSum(rows, x);
}

// The pixels of `out_spans` (see descriptor_blur_kernels.h): each source row's horizontal
// sums (its columns of `sum_spans`) go into ring row (y % kBlurRing) once, and each output row
// reads its 7, reflected at the top and bottom, from there.
template <class L>
void BlurImageLanes(const uint8_t* src, ptrdiff_t src_step, int width, int height, const ColumnSpan* out_spans,
                    const ColumnSpan* sum_spans, int16_t* ring, uint8_t* dst, ptrdiff_t dst_step) {
  int summed = -1;  // the last source row whose sums are in the ring
  for (int y = 0; y < height; ++y) {
    const int needed = y + kBlurRadius < height ? y + kBlurRadius : height - 1;
    while (summed < needed) {
      ++summed;
      const ColumnSpan& sum = sum_spans[summed];
      if (sum.begin < sum.end) {
        HorizontalSpan<L>(src + summed * src_step, width, sum.begin, sum.end, ring + (summed % kBlurRing) * width);
      }
    }
    const ColumnSpan& span = out_spans[y];
    if (span.begin >= span.end) continue;
    const int16_t* rows[2 * kBlurRadius + 1];
    for (int j = 0; j <= 2 * kBlurRadius; ++j) {
      rows[j] = ring + (Reflect101(y + j - kBlurRadius, height) % kBlurRing) * width;
    }
    VerticalSpan<L>(rows, span.begin, span.end, dst + y * dst_step);
  }
}

}  // namespace
}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_DESCRIPTOR_BLUR_LANES_H_
