// What this process's floating-point results depend on, for MissionSummary.numerics
// (docs/determinism.md): the libm variant, the build flags of our code, the CPU and the vector
// features glibc sees, and OpenCV's dispatch. The mission adds its scene's ray kernels.
#ifndef UAVRECON_SIM_NUMERICS_NUMERICS_REPORT_H_
#define UAVRECON_SIM_NUMERICS_NUMERICS_REPORT_H_

#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::numerics {

// The -march and floating-point flags our code was built with, e.g.
// "x86-64-v2 -ffp-contract=off".
const char* BuildFlags();

// True when BuildFlags() are the portable build's (x86-64-v2, no FMA contraction): a build
// for another -march uses other vector code in Eigen and ours, and other results.
bool BuildIsPortable();

// Thread-safe. `portable` is portable mode (numerics_mode.h) && LibmIsPortable() &&
// BuildIsPortable(); `ray_kernels` is left empty (the scene's Embree device knows it).
uavrecon::v1::NumericsInfo DescribeProcessNumerics();

}  // namespace uavrecon::numerics

#endif  // UAVRECON_SIM_NUMERICS_NUMERICS_REPORT_H_
