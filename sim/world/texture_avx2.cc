// Texture sampling eight at a time in AVX2 (texture_kernels.h). Texture's SSE4.1 path
// (texture.cc, SampleLevel4 and SampleAtLod4) is repeated here lane for lane: the same
// operations in the same order, so the same bits. This file alone is built with -mavx2
// (sim/world/CMakeLists.txt; never -mfma, which would fuse and round differently), and
// Texture calls it only when the CPU has AVX2. It includes only the intrinsics and a header of
// plain declarations: anything inline with external linkage compiled here could be the copy
// the linker keeps for every caller, and crash a CPU without AVX2.
#include "sim/world/texture_kernels.h"

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace uavrecon::world::internal {

#if defined(__AVX2__)
namespace {

// Two 8-byte texel pairs, at texels + a and texels + b, as (a, a + 1, b, b + 1).
__m128 LoadPairs(const float* texels, int a, int b) {
  const __m128 low = _mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(texels + a));
  return _mm_loadh_pi(low, reinterpret_cast<const __m64*>(texels + b));
}

// The eight texels at index[0..8) into *left and their right neighbours into *right.
void LoadRow(const float* texels, const int index[8], __m256* left, __m256* right) {
  // Lane 0 holds samples 0-3, lane 1 samples 4-7, as (left, right) pairs of two samples each.
  const __m256 first = _mm256_insertf128_ps(_mm256_castps128_ps256(LoadPairs(texels, index[0], index[1])),
                                            LoadPairs(texels, index[4], index[5]), 1);
  const __m256 second = _mm256_insertf128_ps(_mm256_castps128_ps256(LoadPairs(texels, index[2], index[3])),
                                             LoadPairs(texels, index[6], index[7]), 1);
  *left = _mm256_shuffle_ps(first, second, _MM_SHUFFLE(2, 0, 2, 0));
  *right = _mm256_shuffle_ps(first, second, _MM_SHUFFLE(3, 1, 3, 1));
}

// SampleLevel4 (texture.cc) in eight lanes.
__m256 SampleLevel8(const TextureLevelView& l, __m256 u_m, __m256 v_m) {
  const __m256 scale = _mm256_set1_ps(l.texels_per_m), half = _mm256_set1_ps(0.5f);
  const __m256 x = _mm256_sub_ps(_mm256_mul_ps(u_m, scale), half);
  const __m256 y = _mm256_sub_ps(_mm256_mul_ps(v_m, scale), half);
  const __m256 fx = _mm256_floor_ps(x), fy = _mm256_floor_ps(y);
  const __m256 ax = _mm256_sub_ps(x, fx), ay = _mm256_sub_ps(y, fy);
  const __m256i ix = _mm256_cvttps_epi32(fx), iy = _mm256_cvttps_epi32(fy);
  const __m256i x_mask = _mm256_set1_epi32(l.width - 1), y_mask = _mm256_set1_epi32(l.height - 1);
  const __m256i row_stride = _mm256_set1_epi32(l.stride);
  const __m256i x0 = _mm256_and_si256(ix, x_mask);
  const __m256i row0 = _mm256_mullo_epi32(_mm256_and_si256(iy, y_mask), row_stride);
  const __m256i row1 =
      _mm256_mullo_epi32(_mm256_and_si256(_mm256_add_epi32(iy, _mm256_set1_epi32(1)), y_mask), row_stride);
  alignas(32) int i0[8], i1[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(i0), _mm256_add_epi32(row0, x0));
  _mm256_store_si256(reinterpret_cast<__m256i*>(i1), _mm256_add_epi32(row1, x0));
  __m256 t00, t01, t10, t11;
  LoadRow(l.texels, i0, &t00, &t01);
  LoadRow(l.texels, i1, &t10, &t11);
  const __m256 top = _mm256_add_ps(t00, _mm256_mul_ps(ax, _mm256_sub_ps(t01, t00)));
  const __m256 bottom = _mm256_add_ps(t10, _mm256_mul_ps(ax, _mm256_sub_ps(t11, t10)));
  return _mm256_add_ps(top, _mm256_mul_ps(ay, _mm256_sub_ps(bottom, top)));
}

// The smallest of eight levels.
int MinLane(__m256i levels) {
  __m256i m = _mm256_min_epi32(levels, _mm256_permute2x128_si256(levels, levels, 1));
  m = _mm256_min_epi32(m, _mm256_shuffle_epi32(m, _MM_SHUFFLE(1, 0, 3, 2)));
  m = _mm256_min_epi32(m, _mm256_shuffle_epi32(m, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm_cvtsi128_si32(_mm256_castsi256_si128(m));
}

// Four interleaved samples from `samples`, and the four after them in the upper lane.
__m256 LoadSamples(const float* samples, int first) {
  return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(samples + 4 * first)),
                              _mm_loadu_ps(samples + 4 * (first + 4)), 1);
}

}  // namespace
#endif

int SampleAtLodInterleavedAvx2(const TextureLevelView* levels, int level_count, const float* samples, int begin,
                               int count, float* albedo) {
  int i = begin;
#if defined(__AVX2__)
  const __m256 top_level = _mm256_set1_ps(static_cast<float>(level_count - 1));
  for (; i + 8 <= count; i += 8) {
    // Samples i..i+3 in the lower lanes, i+4..i+7 in the upper: transposed within each lane
    // into (u_m, v_m, lod) vectors in sample order.
    const __m256 r0 = LoadSamples(samples, i), r1 = LoadSamples(samples, i + 1);
    const __m256 r2 = LoadSamples(samples, i + 2), r3 = LoadSamples(samples, i + 3);
    const __m256 uv01 = _mm256_unpacklo_ps(r0, r1), uv23 = _mm256_unpacklo_ps(r2, r3);
    const __m256 lod01 = _mm256_unpackhi_ps(r0, r1), lod23 = _mm256_unpackhi_ps(r2, r3);
    const __m256 u = _mm256_shuffle_ps(uv01, uv23, _MM_SHUFFLE(1, 0, 1, 0));
    const __m256 v = _mm256_shuffle_ps(uv01, uv23, _MM_SHUFFLE(3, 2, 3, 2));
    const __m256 lod = _mm256_shuffle_ps(lod01, lod23, _MM_SHUFFLE(1, 0, 1, 0));
    const __m256 clamped = _mm256_min_ps(_mm256_max_ps(lod, _mm256_setzero_ps()), top_level);
    const __m256i fine = _mm256_cvttps_epi32(clamped);
    const __m256 blend = _mm256_sub_ps(clamped, _mm256_cvtepi32_ps(fine));
    // Blends under 1/64 keep the finer level alone. (A lane at the top level has blend 0.)
    const __m256 blended = _mm256_cmp_ps(blend, _mm256_set1_ps(1.0f / 64), _CMP_GE_OS);
    const int level = _mm_cvtsi128_si32(_mm256_castsi256_si128(fine));
    if (_mm256_movemask_epi8(_mm256_cmpeq_epi32(fine, _mm256_set1_epi32(level))) == -1) {
      // The usual case: the eight share their finer level.
      __m256 a = SampleLevel8(levels[level], u, v);
      if (level + 1 < level_count && _mm256_movemask_ps(blended) != 0) {
        const __m256 b = SampleLevel8(levels[level + 1], u, v);
        a = _mm256_blendv_ps(a, _mm256_add_ps(a, _mm256_mul_ps(blend, _mm256_sub_ps(b, a))), blended);
      }
      _mm256_storeu_ps(albedo + i, a);
      continue;
    }
    // Eight across a change of level: each lane's finer level is `lower` or lower + 1 (else
    // they are left to the caller). Every level the eight need is sampled in all lanes and
    // each lane takes its own two, so each gets the same arithmetic as above.
    const int lower = MinLane(fine);
    const __m256i upper_lanes = _mm256_cmpeq_epi32(fine, _mm256_set1_epi32(lower + 1));
    const __m256i lower_lanes = _mm256_cmpeq_epi32(fine, _mm256_set1_epi32(lower));
    if (_mm256_movemask_epi8(_mm256_or_si256(lower_lanes, upper_lanes)) != -1) break;
    const __m256 upper = _mm256_castsi256_ps(upper_lanes);
    // lower + 1 exists (some lane is there), and is the coarser level of the lower lanes.
    const __m256 middle = SampleLevel8(levels[lower + 1], u, v);
    const __m256 a = _mm256_blendv_ps(SampleLevel8(levels[lower], u, v), middle, upper);
    __m256 coarser = middle;
    if (lower + 2 < level_count && _mm256_movemask_ps(_mm256_and_ps(blended, upper)) != 0) {
      coarser = _mm256_blendv_ps(middle, SampleLevel8(levels[lower + 2], u, v), upper);
    }
    _mm256_storeu_ps(albedo + i,
                     _mm256_blendv_ps(a, _mm256_add_ps(a, _mm256_mul_ps(blend, _mm256_sub_ps(coarser, a))), blended));
  }
#else
  (void)levels, (void)level_count, (void)samples, (void)count, (void)albedo;
#endif
  return i;
}

}  // namespace uavrecon::world::internal
