// The voxel loop of UniformTSDFVolume::IntegrateWithDepthToCameraDistanceMultiplier (Open3D
// 0.16, pipelines/integration/UniformTSDFVolume.cpp) for one volume unit: the scalar form
// (tsdf_fusion.cc) and AVX2's, eight y columns at a time (tsdf_fusion_avx2.cc, the one file
// built with -mavx2, called only when the CPU has AVX2).
//
// Every value is computed in Open3D's types and order, so every form gives its bits:
// - a column (x, y) starts at float(float(h + v * x) + origin), a double sum, and its camera
//   point is Eigen's Matrix4f * Vector4f, ((r0 X + r1 Y) + r2 Z) + r3 (Eigen's packet product
//   without FMA);
// - along z the camera point accumulates one voxel's step per voxel (a running float sum,
//   which is why the lanes are y columns, each with its own sum);
// - u = (X fx) / Z + cx + 0.5, truncated; the TSDF update (t w + tsdf) / (w + 1), w + 1.
//
// Include only from those two files. Everything here has internal linkage (an unnamed
// namespace) and the header includes nothing with inline code but the intrinsics: a function
// compiled with -mavx2 that had external linkage could be the copy the linker keeps for every
// caller, and crash a CPU without AVX2.
#ifndef UAVRECON_SIM_DENSE_TSDF_FUSION_LANES_H_
#define UAVRECON_SIM_DENSE_TSDF_FUSION_LANES_H_

#include <stddef.h>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "sim/dense/tsdf_fusion_kernels.h"

namespace uavrecon::dense::internal {
namespace {  // internal linkage on purpose: see above

// The world coordinate of voxel centre `i` along `axis` (Open3D's float(h + v * i + origin)).
inline float VoxelCentre(const UnitFusion& u, int axis, int i) {
  return static_cast<float>(static_cast<double>(u.half_voxel_m + u.voxel_m * static_cast<float>(i)) + u.origin_m[axis]);
}

// Row `k` of the camera point of world point (X, Y, Z, 1).
inline float CameraRow(const UnitFusion& u, int k, float X, float Y, float Z) {
  return ((u.rotation[k][0] * X + u.rotation[k][1] * Y) + u.rotation[k][2] * Z) + u.rotation[k][3];
}

// One voxel at camera point c: Open3D's tests and update, in its order.
inline void FuseVoxel(const UnitFusion& u, const float c[3], float* voxel) {
  if (c[2] <= 0) return;
  const float u_f = c[0] * u.fx / c[2] + u.cx + 0.5f;
  const float v_f = c[1] * u.fy / c[2] + u.cy + 0.5f;
  if (!(u_f >= 0.0001f && u_f < u.safe_width && v_f >= 0.0001f && v_f < u.safe_height)) return;
  const ptrdiff_t pixel = static_cast<ptrdiff_t>(static_cast<int>(v_f)) * u.width + static_cast<int>(u_f);
  const float d = u.depth_m[pixel];
  if (d <= 0.0f) return;
  const float sdf = (d - c[2]) * u.distance_per_depth[pixel];
  if (sdf > -u.truncation_m) {
    const float scaled = sdf * u.inverse_truncation;
    const float tsdf = scaled < 1.0f ? scaled : 1.0f;  // std::min(1.0f, scaled)
    voxel[0] = (voxel[0] * voxel[1] + tsdf) / (voxel[1] + 1.0f);
    voxel[1] += 1.0f;
  }
}

inline void FuseColumnScalar(const UnitFusion& u, int x, int y) {
  const float X = VoxelCentre(u, 0, x), Y = VoxelCentre(u, 1, y), Z = VoxelCentre(u, 2, 0);
  float c[3] = {CameraRow(u, 0, X, Y, Z), CameraRow(u, 1, X, Y, Z), CameraRow(u, 2, X, Y, Z)};
  const int r = u.resolution;
  float* voxel = u.tsdf + (static_cast<ptrdiff_t>(x) * r * r + static_cast<ptrdiff_t>(y) * r) * u.voxel_stride;
  for (int z = 0; z < r; ++z, voxel += u.voxel_stride) {
    FuseVoxel(u, c, voxel);
    for (int k = 0; k < 3; ++k) c[k] += u.z_step[k];
  }
}

#if defined(__AVX2__)
// Columns (x, y0 .. y0 + 7), their z voxels in step: the projection, both image lookups and
// the update's arithmetic for all eight lanes, the stores lane by lane where a voxel is fused.
inline void FuseColumnsAvx2(const UnitFusion& u, int x, int y0) {
  float X = VoxelCentre(u, 0, x), Z = VoxelCentre(u, 2, 0);
  alignas(32) float Y[8];
  for (int i = 0; i < 8; ++i) Y[i] = VoxelCentre(u, 1, y0 + i);
  const __m256 vx = _mm256_set1_ps(X), vy = _mm256_load_ps(Y), vz = _mm256_set1_ps(Z);
  __m256 c[3];
  for (int k = 0; k < 3; ++k) {
    const __m256 xy = _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(u.rotation[k][0]), vx),
                                    _mm256_mul_ps(_mm256_set1_ps(u.rotation[k][1]), vy));
    c[k] = _mm256_add_ps(_mm256_add_ps(xy, _mm256_mul_ps(_mm256_set1_ps(u.rotation[k][2]), vz)),
                         _mm256_set1_ps(u.rotation[k][3]));
  }
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f), half = _mm256_set1_ps(0.5f);
  const __m256 low = _mm256_set1_ps(0.0001f), safe_w = _mm256_set1_ps(u.safe_width), safe_h = _mm256_set1_ps(u.safe_height);
  const __m256 fx = _mm256_set1_ps(u.fx), fy = _mm256_set1_ps(u.fy), cx = _mm256_set1_ps(u.cx), cy = _mm256_set1_ps(u.cy);
  const __m256 neg_trunc = _mm256_set1_ps(-u.truncation_m), inv_trunc = _mm256_set1_ps(u.inverse_truncation);
  const __m256i width = _mm256_set1_epi32(u.width);
  const int r = u.resolution;
  // Float offsets of lane i's voxel from lane 0's (one y column apart).
  const __m256i lane_offsets = _mm256_mullo_epi32(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7),
                                                  _mm256_set1_epi32(static_cast<int>(r * u.voxel_stride)));
  float* voxel = u.tsdf + (static_cast<ptrdiff_t>(x) * r * r + static_cast<ptrdiff_t>(y0) * r) * u.voxel_stride;
  for (int z = 0; z < r; ++z, voxel += u.voxel_stride) {
    const __m256 in_front = _mm256_cmp_ps(c[2], zero, _CMP_GT_OQ);
    const __m256 u_f = _mm256_add_ps(_mm256_add_ps(_mm256_div_ps(_mm256_mul_ps(c[0], fx), c[2]), cx), half);
    const __m256 v_f = _mm256_add_ps(_mm256_add_ps(_mm256_div_ps(_mm256_mul_ps(c[1], fy), c[2]), cy), half);
    __m256 valid = _mm256_and_ps(in_front, _mm256_and_ps(_mm256_cmp_ps(u_f, low, _CMP_GE_OQ), _mm256_cmp_ps(u_f, safe_w, _CMP_LT_OQ)));
    valid = _mm256_and_ps(valid, _mm256_and_ps(_mm256_cmp_ps(v_f, low, _CMP_GE_OQ), _mm256_cmp_ps(v_f, safe_h, _CMP_LT_OQ)));
    if (_mm256_movemask_ps(valid) != 0) {
      const __m256i pixel = _mm256_add_epi32(_mm256_mullo_epi32(_mm256_cvttps_epi32(v_f), width), _mm256_cvttps_epi32(u_f));
      const __m256i safe_pixel = _mm256_and_si256(pixel, _mm256_castps_si256(valid));
      const __m256 d = _mm256_mask_i32gather_ps(zero, u.depth_m, safe_pixel, valid, 4);
      const __m256 with_depth = _mm256_and_ps(valid, _mm256_cmp_ps(d, zero, _CMP_GT_OQ));
      const __m256 per_depth = _mm256_mask_i32gather_ps(zero, u.distance_per_depth, safe_pixel, with_depth, 4);
      const __m256 sdf = _mm256_mul_ps(_mm256_sub_ps(d, c[2]), per_depth);
      const __m256 fused = _mm256_and_ps(with_depth, _mm256_cmp_ps(sdf, neg_trunc, _CMP_GT_OQ));
      int lanes = _mm256_movemask_ps(fused);
      if (lanes != 0) {
        const __m256 tsdf = _mm256_min_ps(_mm256_mul_ps(sdf, inv_trunc), one);  // (s < 1) ? s : 1
        const __m256 old_t = _mm256_mask_i32gather_ps(zero, voxel, lane_offsets, fused, 4);
        const __m256 old_w = _mm256_mask_i32gather_ps(zero, voxel + 1, lane_offsets, fused, 4);
        alignas(32) float new_t[8], new_w[8];
        _mm256_store_ps(new_t, _mm256_div_ps(_mm256_add_ps(_mm256_mul_ps(old_t, old_w), tsdf), _mm256_add_ps(old_w, one)));
        _mm256_store_ps(new_w, _mm256_add_ps(old_w, one));
        for (; lanes != 0; lanes &= lanes - 1) {
          const int i = __builtin_ctz(static_cast<unsigned>(lanes));
          float* v = voxel + static_cast<ptrdiff_t>(i) * r * u.voxel_stride;
          v[0] = new_t[i];
          v[1] = new_w[i];
        }
      }
    }
    for (int k = 0; k < 3; ++k) c[k] = _mm256_add_ps(c[k], _mm256_set1_ps(u.z_step[k]));
  }
}
#endif

}  // namespace
}  // namespace uavrecon::dense::internal

#endif  // UAVRECON_SIM_DENSE_TSDF_FUSION_LANES_H_
