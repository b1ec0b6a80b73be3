// What the CPU this process runs on can do, for our kernels that choose their instructions at
// run time (sim/camera/round_object_lanes.h, sim/slam/fast_corners_lanes.h). Every path of
// such a kernel gives the same bits (each is tested against its scalar form): this chooses
// speed, never results (docs/determinism.md).
//
// UAVRECON_KERNELS_MAX_ISA=sse4.1 in the environment keeps them on their SSE4.1 paths, as on
// a CPU without AVX2 (the cross-ISA test's x86-64-v2 variant); any other value, or none,
// leaves the choice to the CPU.
#ifndef UAVRECON_BASE_CPU_FEATURES_H_
#define UAVRECON_BASE_CPU_FEATURES_H_

#include <cstdlib>
#include <cstring>

namespace uavrecon::base {

// True when our kernels may use AVX2: the CPU has it and UAVRECON_KERNELS_MAX_ISA does not
// say sse4.1. Read once; thread-safe. False off x86-64.
inline bool CpuHasAvx2() {
#if defined(__x86_64__)
  static const bool use_avx2 = [] {
    const char* limit = std::getenv("UAVRECON_KERNELS_MAX_ISA");
    if (limit != nullptr && std::strcmp(limit, "sse4.1") == 0) return false;
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return use_avx2;
#else
  return false;
#endif
}

// The instruction set our run-time-chosen kernels use: "avx2" or "sse4.1" (for the mission
// summary's numerics).
inline const char* KernelIsa() { return CpuHasAvx2() ? "avx2" : "sse4.1"; }

}  // namespace uavrecon::base

#endif  // UAVRECON_BASE_CPU_FEATURES_H_
