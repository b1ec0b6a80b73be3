// What the CPU this process runs on can do, for kernels that choose their instructions at run
// time. Such a kernel must give the same bits on every path (each is tested against its
// scalar form): this chooses speed, never results (docs/determinism.md).
#ifndef UAVRECON_BASE_CPU_FEATURES_H_
#define UAVRECON_BASE_CPU_FEATURES_H_

namespace uavrecon::base {

// True when the CPU has AVX2 (the answer is read once; thread-safe). False off x86-64.
inline bool CpuHasAvx2() {
#if defined(__x86_64__)
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  return has_avx2;
#else
  return false;
#endif
}

}  // namespace uavrecon::base

#endif  // UAVRECON_BASE_CPU_FEATURES_H_
