// The fusion's voxel loop in AVX2 (tsdf_fusion_lanes.h). This file alone is built with -mavx2
// (sim/dense/CMakeLists.txt), and FuseDepth calls it only when the CPU has AVX2. It includes
// nothing with inline code of its own: see the lanes header.
#include "sim/dense/tsdf_fusion_kernels.h"
#include "sim/dense/tsdf_fusion_lanes.h"

namespace uavrecon::dense::internal {

bool FuseUnitAvx2(const UnitFusion& unit) {
#if defined(__AVX2__)
  if (unit.resolution % 8 != 0) return false;
  for (int x = 0; x < unit.resolution; ++x) {
    for (int y = 0; y < unit.resolution; y += 8) FuseColumnsAvx2(unit, x, y);
  }
  return true;
#else
  (void)unit;
  return false;
#endif
}

}  // namespace uavrecon::dense::internal
