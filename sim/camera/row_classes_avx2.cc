// ClassifyRow's uniform blocks eight columns at a time in AVX2 (row_classes.cc has the SSE4.1
// blocks of four these repeat: the same comparisons, the same values stored). This file alone
// is built with -mavx2 (sim/camera/CMakeLists.txt), and ClassifyRow calls it only when the CPU
// has AVX2. It includes only the intrinsics and a header of plain declarations: anything
// inline with external linkage compiled here could be the copy the linker keeps for every
// caller, and crash a CPU without AVX2.
#include "sim/camera/row_classes_kernels.h"

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace uavrecon::camera::internal {

#if defined(__AVX2__)
namespace {

constexpr uint8_t kGround = 1, kObject = 2;  // SampleClass (shading.h); sky is 0

// Eight hits (u, v, lod, light by lane) as eight groups of four floats at `hits`, and their
// columns x .. x + 7.
void StoreHits8(__m256 u, __m256 v, __m256 lod, __m256 light, float* hits, int* columns, int x) {
  for (int half = 0; half < 2; ++half) {
    __m128 a = half == 0 ? _mm256_castps256_ps128(u) : _mm256_extractf128_ps(u, 1);
    __m128 b = half == 0 ? _mm256_castps256_ps128(v) : _mm256_extractf128_ps(v, 1);
    __m128 c = half == 0 ? _mm256_castps256_ps128(lod) : _mm256_extractf128_ps(lod, 1);
    __m128 d = half == 0 ? _mm256_castps256_ps128(light) : _mm256_extractf128_ps(light, 1);
    _MM_TRANSPOSE4_PS(a, b, c, d);
    float* out = hits + 16 * half;
    _mm_storeu_ps(out, a);
    _mm_storeu_ps(out + 4, b);
    _mm_storeu_ps(out + 8, c);
    _mm_storeu_ps(out + 12, d);
  }
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(columns),
                      _mm256_add_epi32(_mm256_set1_epi32(x), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)));
}

void StoreBytes8(uint8_t value, uint8_t* row, int x) {
  _mm_storel_epi64(reinterpret_cast<__m128i*>(row + x), _mm_set1_epi8(static_cast<char>(value)));
}

// Columns [x, x + 8) when all eight are of one kind; false, doing nothing, otherwise.
bool ClassifyEight(const ClassConstants& k, const ClassColumns& in, int x, const ClassOutputs& out) {
  const __m256 ground_t = _mm256_loadu_ps(in.ground_t + x);
  const __m256 t = _mm256_loadu_ps(in.object_t + x);
  const int object = _mm256_movemask_ps(_mm256_cmp_ps(t, ground_t, _CMP_LT_OQ));
  if (object == 0xff) {
    StoreHits8(_mm256_loadu_ps(in.u_m + x), _mm256_loadu_ps(in.v_m + x), _mm256_loadu_ps(in.lod + x),
               _mm256_loadu_ps(in.light + x), out.object_hits + 4 * *out.object_count,
               out.object_x + *out.object_count, x);
    *out.object_count += 8;
    StoreBytes8(kObject, out.class_row, x);
    if (out.depth_row != nullptr) _mm256_storeu_ps(out.depth_row + x, t);
    return true;
  }
  if (object != 0) return false;
  const __m256 infinity = _mm256_set1_ps(__builtin_inff());
  const int ground = _mm256_movemask_ps(_mm256_cmp_ps(ground_t, infinity, _CMP_LT_OQ));
  if (ground == 0) {  // all sky: ground_t is +inf (or NaN, which the scalar test also calls sky)
    StoreBytes8(k.sky_grey, out.image_row, x);
    StoreBytes8(0, out.class_row, x);
    if (out.depth_row != nullptr) _mm256_storeu_ps(out.depth_row + x, infinity);
    return true;
  }
  if (ground != 0xff) return false;
  const __m256 gx = _mm256_loadu_ps(in.ground_x + x), gy = _mm256_loadu_ps(in.ground_y + x);
  const __m256 half = _mm256_set1_ps(k.ground_half_m);
  const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const __m256 inside = _mm256_and_ps(_mm256_cmp_ps(_mm256_and_ps(gx, abs_mask), half, _CMP_LE_OQ),
                                      _mm256_cmp_ps(_mm256_and_ps(gy, abs_mask), half, _CMP_LE_OQ));
  if (_mm256_movemask_ps(inside) != 0xff) return false;
  StoreHits8(gx, gy, _mm256_loadu_ps(in.ground_lod + x), _mm256_set1_ps(k.ground_light),
             out.ground_hits + 4 * *out.ground_count, out.ground_x + *out.ground_count, x);
  *out.ground_count += 8;
  StoreBytes8(kGround, out.class_row, x);
  if (out.depth_row != nullptr) _mm256_storeu_ps(out.depth_row + x, ground_t);
  return true;
}

}  // namespace
#endif

int ClassifyRowBlocksAvx2(const ClassConstants& constants, const ClassColumns& in, int x, int width,
                          const ClassOutputs& out) {
#if defined(__AVX2__)
  for (; x + 8 <= width; x += 8) {
    if (!ClassifyEight(constants, in, x, out)) break;
  }
#else
  (void)constants, (void)in, (void)width, (void)out;
#endif
  return x;
}

}  // namespace uavrecon::camera::internal
