// IntensityCentroid::Of in AVX2 (intensity_centroid_kernels.h): the SSE2 form's sums over 32
// columns in one register instead of 16. This file alone is built with -mavx2
// (sim/slam/CMakeLists.txt) and called only when the CPU has AVX2; it includes only the
// intrinsics and a header of plain declarations, so no inline function compiled here can be
// the copy the linker keeps for other callers.
#include "sim/slam/intensity_centroid_kernels.h"

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace uavrecon::slam::internal {

bool IntensityCentroidAvx2(const uint8_t* centre, int step, const int16_t* u_weight, const int16_t* v_weight,
                           int* m10, int* m01) {
#if defined(__AVX2__)
  // Columns -16..-1 and 0..15 of a row, widened to 16 bits.
  auto widen = [](const uint8_t* row, __m256i* left, __m256i* right) {
    *left = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row - 16)));
    *right = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row)));
  };
  // Row v's weights of columns -16..-1 (half 0) or 0..15 (half 1).
  auto weights = [](const int16_t* w, int v, int half) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w + 32 * v + 16 * half));
  };
  __m256i left, right;
  widen(centre, &left, &right);
  __m256i sum10 = _mm256_add_epi32(_mm256_madd_epi16(left, weights(u_weight, 0, 0)),
                                   _mm256_madd_epi16(right, weights(u_weight, 0, 1)));
  __m256i sum01 = _mm256_setzero_si256();
  for (int v = 1; v <= 15; ++v) {
    __m256i plus_left, plus_right, minus_left, minus_right;
    widen(centre + v * step, &plus_left, &plus_right);
    widen(centre - v * step, &minus_left, &minus_right);
    // 16-bit sums and differences (|.| <= 510), multiplied and paired into 32 bits.
    const __m256i sum_left = _mm256_add_epi16(plus_left, minus_left);
    const __m256i sum_right = _mm256_add_epi16(plus_right, minus_right);
    const __m256i difference_left = _mm256_sub_epi16(plus_left, minus_left);
    const __m256i difference_right = _mm256_sub_epi16(plus_right, minus_right);
    sum10 = _mm256_add_epi32(sum10, _mm256_madd_epi16(sum_left, weights(u_weight, v, 0)));
    sum10 = _mm256_add_epi32(sum10, _mm256_madd_epi16(sum_right, weights(u_weight, v, 1)));
    sum01 = _mm256_add_epi32(sum01, _mm256_madd_epi16(difference_left, weights(v_weight, v, 0)));
    sum01 = _mm256_add_epi32(sum01, _mm256_madd_epi16(difference_right, weights(v_weight, v, 1)));
  }
  alignas(32) int32_t lanes10[8], lanes01[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes10), sum10);
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes01), sum01);
  int total10 = 0, total01 = 0;
  for (int i = 0; i < 8; ++i) {
    total10 += lanes10[i];
    total01 += lanes01[i];
  }
  *m10 = total10;
  *m01 = total01;
  return true;
#else
  (void)centre, (void)step, (void)u_weight, (void)v_weight, (void)m10, (void)m01;
  return false;
#endif
}

}  // namespace uavrecon::slam::internal
