// The round object's row kernel in AVX2's four doubles (round_object_lanes.h). This file alone
// is built with -mavx2 (sim/camera/CMakeLists.txt; never -mfma, so no operation is fused and
// the bits stay SSE4.1's and the scalar code's), and IntersectRoundObjectRow calls it only
// when the CPU has AVX2. It includes nothing with inline code of its own: see the lanes header.
#include "sim/camera/round_object_lanes.h"
#include "sim/camera/round_object_types.h"

namespace uavrecon::camera::internal {

int IntersectRoundObjectRowAvx2(const RoundObject& object, const float origin[3], const float* dx, const float* dy,
                                const float* dz, int x0, int x1, float* t, const SurfaceColumns& surface) {
#if defined(__AVX2__)
  return IntersectRowLanes<Avx2Lanes>(object, origin, dx, dy, dz, x0, x1, t, surface);
#else
  (void)object, (void)origin, (void)dx, (void)dy, (void)dz, (void)x1, (void)t, (void)surface;
  return x0;
#endif
}

}  // namespace uavrecon::camera::internal
