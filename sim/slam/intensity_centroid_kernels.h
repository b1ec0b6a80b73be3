// The AVX2 form of IntensityCentroid::Of (intensity_centroid.h), declared in a header with no
// inline code so that the file built for AVX2 (intensity_centroid_avx2.cc) can include it.
#ifndef UAVRECON_SIM_SLAM_INTENSITY_CENTROID_KERNELS_H_
#define UAVRECON_SIM_SLAM_INTENSITY_CENTROID_KERNELS_H_

#include <cstdint>

namespace uavrecon::slam::internal {

// The moments m10 and m01 of the circular patch of radius 15 centred at `centre` (rows `step`
// bytes apart; columns -16..15 of rows -15..15 are read), with `u_weight` and `v_weight` the
// 16 rows of 32 column weights IntensityCentroid keeps, row after row (u or v inside the
// circle, else 0):
// 32 columns of a row pair at a time, integer sums, so exactly the scalar form's values.
// Requires base::CpuHasAvx2(); returns false and does nothing when the build cannot make AVX2
// code.
bool IntensityCentroidAvx2(const uint8_t* centre, int step, const int16_t* u_weight, const int16_t* v_weight,
                           int* m10, int* m01);

}  // namespace uavrecon::slam::internal

#endif  // UAVRECON_SIM_SLAM_INTENSITY_CENTROID_KERNELS_H_
