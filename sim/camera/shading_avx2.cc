// TraceRowToGround's and PrepareSurfaceRow's columns eight at a time in AVX2 (shading.h has
// the SSE4.1 forms these repeat lane for lane: the same operations in the same order, so the
// same bits). This file alone is built with -mavx2 (sim/camera/CMakeLists.txt), and those two
// call it only when the CPU has AVX2. It includes only the intrinsics and a header of plain declarations:
// anything inline with external linkage compiled here could be the copy the linker keeps for
// every caller, and crash a CPU without AVX2.
#include "sim/camera/shading_kernels.h"

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace uavrecon::camera::internal {

#if defined(__AVX2__)
namespace {

__m256 FastLog2x8(__m256 x) {  // FastLog2 (shading.h) lane by lane
  const __m256i bits = _mm256_castps_si256(x);
  const __m256 exponent = _mm256_cvtepi32_ps(_mm256_sub_epi32(_mm256_srli_epi32(bits, 23), _mm256_set1_epi32(127)));
  const __m256 m = _mm256_sub_ps(
      _mm256_castsi256_ps(_mm256_or_si256(_mm256_and_si256(bits, _mm256_set1_epi32(0x007fffff)),
                                          _mm256_set1_epi32(0x3f800000))),
      _mm256_set1_ps(1.0f));
  __m256 poly = _mm256_add_ps(_mm256_set1_ps(0.32363037f), _mm256_mul_ps(m, _mm256_set1_ps(-0.084285093f)));
  poly = _mm256_add_ps(_mm256_set1_ps(-0.67808149f), _mm256_mul_ps(m, poly));
  poly = _mm256_add_ps(_mm256_set1_ps(1.4385468f), _mm256_mul_ps(m, poly));
  return _mm256_add_ps(exponent, _mm256_mul_ps(m, poly));
}

}  // namespace
#endif

int TraceRowToGroundAvx2(bool ground_below, float ground_lod_offset, const float o[3], const float base[3],
                         const float column0[3], const float* a, int width, const GroundRowColumns& row) {
#if defined(__AVX2__)
  const __m256 inf = _mm256_set1_ps(__builtin_inff()), one = _mm256_set1_ps(1.0f);
  int x = 0;
  for (; x + 8 <= width; x += 8) {
    const __m256 ax = _mm256_loadu_ps(a + x);
    const __m256 dx = _mm256_add_ps(_mm256_set1_ps(base[0]), _mm256_mul_ps(_mm256_set1_ps(column0[0]), ax));
    const __m256 dy = _mm256_add_ps(_mm256_set1_ps(base[1]), _mm256_mul_ps(_mm256_set1_ps(column0[1]), ax));
    const __m256 dz = _mm256_add_ps(_mm256_set1_ps(base[2]), _mm256_mul_ps(_mm256_set1_ps(column0[2]), ax));
    const __m256 norm_sq = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy)), _mm256_mul_ps(dz, dz));
    const __m256 inverse_norm = _mm256_div_ps(one, _mm256_sqrt_ps(norm_sq));
    __m256 t = inf;
    if (ground_below) {
      t = _mm256_blendv_ps(inf, _mm256_div_ps(_mm256_set1_ps(-o[2]), dz), _mm256_cmp_ps(dz, _mm256_setzero_ps(), _CMP_LT_OQ));
    }
    const __m256 cos_incidence =
        _mm256_max_ps(_mm256_mul_ps(_mm256_xor_ps(dz, _mm256_set1_ps(-0.0f)), inverse_norm), _mm256_set1_ps(0.05f));
    const __m256 lod = _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(0.5f), FastLog2x8(_mm256_div_ps(_mm256_mul_ps(t, t), cos_incidence))),
                                     _mm256_set1_ps(ground_lod_offset));
    _mm256_storeu_ps(row.dx + x, dx);
    _mm256_storeu_ps(row.dy + x, dy);
    _mm256_storeu_ps(row.dz + x, dz);
    _mm256_storeu_ps(row.inverse_norm + x, inverse_norm);
    _mm256_storeu_ps(row.ground_t + x, t);
    _mm256_storeu_ps(row.ground_x + x, _mm256_add_ps(_mm256_set1_ps(o[0]), _mm256_mul_ps(t, dx)));
    _mm256_storeu_ps(row.ground_y + x, _mm256_add_ps(_mm256_set1_ps(o[1]), _mm256_mul_ps(t, dy)));
    _mm256_storeu_ps(row.ground_lod + x, lod);
  }
  return x;
#else
  (void)ground_below, (void)ground_lod_offset, (void)o, (void)base, (void)column0, (void)a, (void)width, (void)row;
  return 0;
#endif
}

int PrepareSurfaceRowAvx2(const SurfaceLight& p, const float* dx, const float* dy, const float* dz,
                          const float* inverse_norm, const float* t, const float* normal_x, const float* normal_y,
                          const float* normal_z, int x0, int x1, float* lod, float* light) {
  int x = x0;
#if defined(__AVX2__)
  const __m256 sign = _mm256_set1_ps(-0.0f), one = _mm256_set1_ps(1.0f), zero = _mm256_setzero_ps();
  const __m256 light0 = _mm256_set1_ps(p.light[0]), light1 = _mm256_set1_ps(p.light[1]),
               light2 = _mm256_set1_ps(p.light[2]);
  const __m256 ambient = _mm256_set1_ps(p.ambient), lit = _mm256_set1_ps(1.0f - p.ambient);
  for (; x + 8 <= x1; x += 8) {
    const __m256 nx = _mm256_loadu_ps(normal_x + x), ny = _mm256_loadu_ps(normal_y + x), nz = _mm256_loadu_ps(normal_z + x);
    const __m256 inverse_n = _mm256_div_ps(
        one, _mm256_sqrt_ps(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(nx, nx), _mm256_mul_ps(ny, ny)), _mm256_mul_ps(nz, nz))));
    const __m256 n_dot_d = _mm256_add_ps(
        _mm256_add_ps(_mm256_mul_ps(nx, _mm256_loadu_ps(dx + x)), _mm256_mul_ps(ny, _mm256_loadu_ps(dy + x))),
        _mm256_mul_ps(nz, _mm256_loadu_ps(dz + x)));
    const __m256 cos_incidence =
        _mm256_mul_ps(_mm256_andnot_ps(sign, n_dot_d), _mm256_mul_ps(inverse_n, _mm256_loadu_ps(inverse_norm + x)));
    const __m256 n_dot_l =
        _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(nx, light0), _mm256_mul_ps(ny, light1)), _mm256_mul_ps(nz, light2));
    const __m256 diffuse = _mm256_max_ps(_mm256_mul_ps(n_dot_l, inverse_n), zero);  // std::max(0, .)
    const __m256 tx = _mm256_loadu_ps(t + x);
    const __m256 footprint = _mm256_div_ps(_mm256_mul_ps(tx, tx), _mm256_max_ps(_mm256_set1_ps(0.05f), cos_incidence));
    _mm256_storeu_ps(lod + x, _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(0.5f), FastLog2x8(footprint)),
                                            _mm256_set1_ps(p.object_lod_offset)));
    _mm256_storeu_ps(light + x, _mm256_add_ps(ambient, _mm256_mul_ps(lit, diffuse)));
  }
#else
  (void)p, (void)dx, (void)dy, (void)dz, (void)inverse_norm, (void)t, (void)normal_x, (void)normal_y, (void)normal_z,
      (void)x1, (void)lod, (void)light;
#endif
  return x;
}

}  // namespace uavrecon::camera::internal
