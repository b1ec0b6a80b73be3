// Portable libm: glibc's math functions pinned to the variant every x86-64 CPU runs, so that a
// mission gives the same bytes on every x86-64 machine (docs/determinism.md).
//
// glibc 2.36 picks FMA variants of sin, cos, tan, atan, atan2, exp, log, pow and others by
// ifunc when the CPU has FMA and AVX2 (or FMA4), and the SSE2 variants otherwise. The two
// round differently: on 2e7 random arguments sin, cos, exp and pow differ in about 7 of 10,000
// calls, atan2 in 2.5 and log in 0.4 (docs/determinism.md). Every library of a mission calls
// them (Eigen, OpenCV, Bullet, PCL, our own code), and SLAM and flight
// amplify a last-bit difference into a different map. glibc makes the choice while loading
// the process, before main(), and only the GLIBC_TUNABLES environment variable changes it:
// EnsurePortableLibm therefore re-executes the program once with the tunable set.
//
// Float functions (sinf, expf, ...) compute in double and gave the same bits in both variants
// on the same test; they are covered by the same tunable anyway.
#ifndef UAVRECON_SIM_NUMERICS_PORTABLE_LIBM_H_
#define UAVRECON_SIM_NUMERICS_PORTABLE_LIBM_H_

#include <string>
#include <string_view>

#include "absl/status/status.h"

namespace uavrecon::numerics {

// The GLIBC_TUNABLES value that keeps every tunable of `existing` (the variable's current
// value; empty when unset) and adds -FMA and -FMA4 to glibc.cpu.hwcaps, so that glibc selects
// no FMA variant. Masks already present are kept and not repeated.
std::string PortableGlibcTunables(std::string_view existing);

// True when glibc uses no FMA or FMA4 variant in this process: the CPU has neither, or the
// process was started with them masked. (glibc's own view, <sys/platform/x86.h>.)
bool LibmIsPortable();

// The libm variant this process runs: "sse2" when LibmIsPortable(), else "fma".
std::string LibmVariant();

// Call first in main(), before any thread starts, with main's argv. Returns OK at once when
// LibmIsPortable(). Otherwise sets GLIBC_TUNABLES to PortableGlibcTunables(its value) and
// re-executes /proc/self/exe with the same argv and environment: that process returns OK from
// here, this one never returns. Returns FAILED_PRECONDITION, saying why, when the program was
// already re-executed once, or when exec fails: the process then keeps this CPU's libm, and
// its missions label their results machine-specific (NumericsInfo.portable is false).
// Under valgrind or a debugger that does not follow exec, start the program with the variable
// already set (docs/determinism.md) so that no re-exec happens.
absl::Status EnsurePortableLibm(char** argv);

}  // namespace uavrecon::numerics

#endif  // UAVRECON_SIM_NUMERICS_PORTABLE_LIBM_H_
