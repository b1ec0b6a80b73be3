// The epipolar band test in AVX2's four doubles (epipolar_kernels.h). This file alone is built
// with -mavx2 (sim/slam/CMakeLists.txt) and without FMA, and is called only when the CPU has
// AVX2. It includes no header with inline code but the intrinsics: a function compiled with
// -mavx2 that had external linkage could be the copy the linker keeps for every caller.
#include "sim/slam/epipolar_kernels.h"

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace uavrecon::slam::internal {

int NearEpipolarLineAvx2(const double* x, const double* y, const double* threshold, const int* index, int n,
                         double a, double b, double c, double inverse, int* near, int* done) {
#if defined(__AVX2__)
  const __m256d va = _mm256_set1_pd(a), vb = _mm256_set1_pd(b), vc = _mm256_set1_pd(c);
  const __m256d vinverse = _mm256_set1_pd(inverse);
  int count = 0, k = 0;
  for (; k + 4 <= n; k += 4) {
    const __m256d e = _mm256_add_pd(
        _mm256_add_pd(_mm256_mul_pd(va, _mm256_loadu_pd(x + k)), _mm256_mul_pd(vb, _mm256_loadu_pd(y + k))), vc);
    const __m256d distance = _mm256_mul_pd(_mm256_mul_pd(e, e), vinverse);
    // Not greater, unordered included: the scalar !(distance > threshold).
    int pass = _mm256_movemask_pd(_mm256_cmp_pd(distance, _mm256_loadu_pd(threshold + k), _CMP_NGT_UQ));
    for (; pass != 0; pass &= pass - 1) near[count++] = index[k + __builtin_ctz(static_cast<unsigned>(pass))];
  }
  *done = k;
  return count;
#else
  (void)x, (void)y, (void)threshold, (void)index, (void)n, (void)a, (void)b, (void)c, (void)inverse, (void)near;
  *done = 0;
  return 0;
#endif
}

}  // namespace uavrecon::slam::internal
