// FastScores' score and corner-mask kernels in AVX2's 32 bytes (fast_corners_lanes.h). This file alone is built
// with -mavx2 (sim/slam/CMakeLists.txt), and FastScores calls it only when the CPU has AVX2.
// It includes nothing with inline code of its own: see the lanes header.
#include "sim/slam/fast_corners_lanes.h"
#include "sim/slam/fast_corners_kernels.h"

namespace uavrecon::slam::internal {

int ScoreFastRowAvx2(const uint8_t* pixels, const int* steps, int width, int min_threshold, uint8_t* out) {
#if defined(__AVX2__)
  return ScoreRowLanes<Avx2Bytes>(pixels, steps, width, min_threshold, out);
#else
  (void)pixels, (void)steps, (void)width, (void)min_threshold, (void)out;
  return 0;
#endif
}

int FastCornerMasksAvx2(const uint8_t* row, const uint8_t* above, const uint8_t* below, int x0, int x1,
                        int threshold, bool neighbours, uint32_t* candidates, uint32_t* beats) {
#if defined(__AVX2__)
  CornerMasksRowLanes<Avx2Bytes>(row, above, below, x0, x1, threshold, neighbours, candidates, beats);
  return Avx2Bytes::kLanes;
#else
  (void)row, (void)above, (void)below, (void)x0, (void)x1, (void)threshold, (void)neighbours, (void)candidates,
      (void)beats;
  return 0;
#endif
}

}  // namespace uavrecon::slam::internal
