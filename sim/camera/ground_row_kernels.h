// TraceRowToGround's AVX2 kernel (shading.h), declared in a header with no inline code so that
// the file built for AVX2 (ground_row_avx2.cc) can include it.
#ifndef UAVRECON_SIM_CAMERA_GROUND_ROW_KERNELS_H_
#define UAVRECON_SIM_CAMERA_GROUND_ROW_KERNELS_H_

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

}  // namespace uavrecon::camera::internal

#endif  // UAVRECON_SIM_CAMERA_GROUND_ROW_KERNELS_H_
