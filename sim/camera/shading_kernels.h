// The AVX2 kernels of TraceRowToGround and PrepareSurfaceRow (shading.h), declared in a header
// with no inline code so that the file built for AVX2 (shading_avx2.cc) can include it.
#ifndef UAVRECON_SIM_CAMERA_SHADING_KERNELS_H_
#define UAVRECON_SIM_CAMERA_SHADING_KERNELS_H_

namespace uavrecon::camera::internal {

// RowRays' columns (shading.h), by member.
struct GroundRowColumns {
  float *dx, *dy, *dz, *inverse_norm, *ground_t, *ground_x, *ground_y, *ground_lod;
};

// TraceRowToGround for the columns [0, x) of whole groups of eight (x <= width), the same
// arithmetic in AVX2's eight lanes, so the same bits; returns x. Requires base::CpuHasAvx2();
// returns 0 and does nothing when the build cannot make it.
int TraceRowToGroundAvx2(bool ground_below, float ground_lod_offset, const float o[3], const float base[3],
                         const float column0[3], const float* a, int width, const GroundRowColumns& row);

// What PrepareSurfaceRow reads besides the row's rays: ShadeParams' light, ambient and object
// LOD offset.
struct SurfaceLight {
  float light[3];
  float ambient, object_lod_offset;
};

// PrepareSurfaceRow for the columns [x0, x) of whole groups of eight from x0 (x <= x1), the
// same arithmetic in AVX2's eight lanes, so the same bits; returns x. Reads the normals
// (normal_*) and the rays (dx, dy, dz, inverse_norm) and writes lod and light at each column.
// Requires base::CpuHasAvx2(); returns x0 and does nothing when the build cannot make it.
int PrepareSurfaceRowAvx2(const SurfaceLight& p, const float* dx, const float* dy, const float* dz,
                          const float* inverse_norm, const float* t, const float* normal_x, const float* normal_y,
                          const float* normal_z, int x0, int x1, float* lod, float* light);

}  // namespace uavrecon::camera::internal

#endif  // UAVRECON_SIM_CAMERA_SHADING_KERNELS_H_
