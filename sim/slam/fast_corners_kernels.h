// FastScores' row kernels (fast_corners.h), declared in a header with no inline code so that
// the file built for AVX2 (fast_corners_avx2.cc) can include it. Each scores the whole groups
// of its lanes of a row of `width` pixels from `pixels` (which need the circle's 3 px around
// them; `steps` are the 16 circle pixels' offsets) into `out`, as the scalar score would, and
// returns the first x it left (the scalar one does them all). The AVX2 one requires
// base::CpuHasAvx2(); a kernel the build cannot make does nothing and returns 0.
#ifndef UAVRECON_SIM_SLAM_FAST_CORNERS_KERNELS_H_
#define UAVRECON_SIM_SLAM_FAST_CORNERS_KERNELS_H_

#include <stdint.h>

namespace uavrecon::slam::internal {

int ScoreFastRowScalar(const uint8_t* pixels, const int* steps, int width, int min_threshold, uint8_t* out);
int ScoreFastRowSse2(const uint8_t* pixels, const int* steps, int width, int min_threshold, uint8_t* out);
int ScoreFastRowAvx2(const uint8_t* pixels, const int* steps, int width, int min_threshold, uint8_t* out);

// AppendCorners' per-block masks of one score row (CornerMasksRowLanes in
// fast_corners_lanes.h); each returns its block width (16 for SSE2, 32 for AVX2), or 0, doing
// nothing, when the build cannot make it. The AVX2 one requires base::CpuHasAvx2().
int FastCornerMasksSse2(const uint8_t* row, const uint8_t* above, const uint8_t* below, int x0, int x1,
                        int threshold, bool neighbours, uint32_t* candidates, uint32_t* beats);
int FastCornerMasksAvx2(const uint8_t* row, const uint8_t* above, const uint8_t* below, int x0, int x1,
                        int threshold, bool neighbours, uint32_t* candidates, uint32_t* beats);

}  // namespace uavrecon::slam::internal

#endif  // UAVRECON_SIM_SLAM_FAST_CORNERS_KERNELS_H_
