// The voxel loop of one Open3D volume unit's fusion (tsdf_fusion.h), declared in a header with
// no inline code so that the file built for AVX2 (tsdf_fusion_avx2.cc) can include it.
#ifndef UAVRECON_SIM_DENSE_TSDF_FUSION_KERNELS_H_
#define UAVRECON_SIM_DENSE_TSDF_FUSION_KERNELS_H_

#include <stddef.h>

namespace uavrecon::dense::internal {

// What UniformTSDFVolume::IntegrateWithDepthToCameraDistanceMultiplier (Open3D 0.16) derives
// from its arguments before its loop, in its types. Plain data, so the AVX2 file needs no
// Open3D or Eigen header.
struct UnitFusion {
  int resolution;                      // voxels per unit edge
  double origin_m[3];                  // the unit's corner
  float voxel_m, half_voxel_m;         // voxel_length_f, half_voxel_length_f
  float rotation[3][4];                // extrinsic_f, rows 0-2 (world -> camera)
  float z_step[3];                     // extrinsic_scaled_f(0..2, 2): one voxel along z
  float fx, fy, cx, cy;                // pixels
  float safe_width, safe_height;       // width - 0.0001f, height - 0.0001f
  float truncation_m, inverse_truncation;
  int width;                           // of the two images, row-major, `width` floats a row
  const float* depth_m;                // 0 where none
  const float* distance_per_depth;     // CreateDepthToCameraDistanceMultiplierFloatImage
  float* tsdf;                         // voxel 0's tsdf_; its weight_ follows it
  ptrdiff_t voxel_stride;              // floats from one voxel's tsdf_ to the next one's
};

// Fuses the unit's voxels (index x * r * r + y * r + z) as Open3D's loop does, bit for bit.
void FuseUnitScalar(const UnitFusion& unit);
// The same, eight y columns at a time. Requires base::CpuHasAvx2(); returns false and does
// nothing when the build cannot make it or the resolution is not a multiple of 8 (the caller
// then takes the scalar form).
bool FuseUnitAvx2(const UnitFusion& unit);

}  // namespace uavrecon::dense::internal

#endif  // UAVRECON_SIM_DENSE_TSDF_FUSION_KERNELS_H_
