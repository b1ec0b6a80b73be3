#include "sim/dense/fusion_region.h"

#include <cmath>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "base/check.h"

namespace uavrecon::dense {

void KeepInsideRegion(const FusionRegion& region, const geometry::StereoCameraModel& camera,
                      const Eigen::Isometry3d& T_world_camera, cv::Mat* depth_m) {
  UAVRECON_CHECK(depth_m->type() == CV_32FC1);
  // Each pixel's point and world point as Contains(T_world_camera * p_camera) computes them,
  // bit for bit: the camera ray's x from a per-column table (the same division), and Eigen's
  // product written out in its order, ((m0 p0 + m1 p1) + m2 p2) + t, two pixels at a time
  // with SSE2 (no fused multiply-add; fusion_region_test.cc checks the bits against Eigen).
  std::vector<double> ray_x(depth_m->cols);
  for (int x = 0; x < depth_m->cols; ++x) ray_x[x] = (x - camera.cx_px) / camera.fx_px;
  const Eigen::Matrix<double, 3, 4> m = T_world_camera.matrix().topRows<3>();
  auto outside = [&](double px, double py, double z) {
    const double wx = ((m(0, 0) * px + m(0, 1) * py) + m(0, 2) * z) + m(0, 3);
    const double wy = ((m(1, 0) * px + m(1, 1) * py) + m(1, 2) * z) + m(1, 3);
    const double wz = ((m(2, 0) * px + m(2, 1) * py) + m(2, 2) * z) + m(2, 3);
    return !(std::sqrt(wx * wx + wy * wy) < region.radius_m && wz > region.min_z_m && wz < region.max_z_m);
  };
  for (int y = 0; y < depth_m->rows; ++y) {
    float* row = depth_m->ptr<float>(y);
    const double ray_y = (y - camera.cy_px) / camera.fy_px;
    int x = 0;
#if defined(__SSE2__)
    auto set = [](double v) { return _mm_set1_pd(v); };
    auto dot = [&](int i, __m128d px, __m128d py, __m128d z) {
      const __m128d sum = _mm_add_pd(_mm_mul_pd(set(m(i, 0)), px), _mm_mul_pd(set(m(i, 1)), py));
      return _mm_add_pd(_mm_add_pd(sum, _mm_mul_pd(set(m(i, 2)), z)), set(m(i, 3)));
    };
    for (; x + 2 <= depth_m->cols; x += 2) {
      const __m128d z = _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + x))));
      const int valid = _mm_movemask_pd(_mm_cmpnle_pd(z, _mm_setzero_pd()));  // !(z <= 0)
      if (valid == 0) continue;
      const __m128d px = _mm_mul_pd(_mm_loadu_pd(ray_x.data() + x), z), py = _mm_mul_pd(set(ray_y), z);
      const __m128d wx = dot(0, px, py, z), wy = dot(1, px, py, z), wz = dot(2, px, py, z);
      const __m128d r = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(wx, wx), _mm_mul_pd(wy, wy)));
      const __m128d inside = _mm_and_pd(_mm_cmplt_pd(r, set(region.radius_m)),
                                        _mm_and_pd(_mm_cmpgt_pd(wz, set(region.min_z_m)), _mm_cmplt_pd(wz, set(region.max_z_m))));
      const int drop = valid & ~_mm_movemask_pd(inside);
      if (drop & 1) row[x] = 0;
      if (drop & 2) row[x + 1] = 0;
    }
#endif
    for (; x < depth_m->cols; ++x) {
      if (row[x] <= 0) continue;
      const double z = row[x];
      if (outside(ray_x[x] * z, ray_y * z, z)) row[x] = 0;
    }
  }
}

}  // namespace uavrecon::dense
