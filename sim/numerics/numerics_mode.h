// How a process does its floating point: portable (the default) or this machine's native
// kernels, chosen by the environment variable UAVRECON_NUMERICS (docs/determinism.md).
//
//   portable  glibc's SSE2 math functions (portable_libm.h) and ray hits decided by our exact
//             test (sim/world/portable_triangles.h): the same result bytes on every x86-64 CPU.
//   native    this CPU's FMA math functions and Embree's own triangle kernels: faster, and the
//             results are specific to the machine (NumericsInfo.portable = false).
#ifndef UAVRECON_SIM_NUMERICS_NUMERICS_MODE_H_
#define UAVRECON_SIM_NUMERICS_NUMERICS_MODE_H_

#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace uavrecon::numerics {

enum class NumericsMode { kPortable, kNative };

// "portable" or "native"; unset or empty is portable. INVALID_ARGUMENT names the variable and
// the value otherwise.
absl::StatusOr<NumericsMode> ParseNumericsMode(std::string_view value);

// The mode of this process, read from UAVRECON_NUMERICS once (thread-safe). A value that does
// not parse counts as portable; ConfigureProcessNumerics reports it.
NumericsMode ProcessNumericsMode();

// Call first in main(), before any thread starts, with main's argv. INVALID_ARGUMENT for a
// bad UAVRECON_NUMERICS (the program should say so and exit). In portable mode it then calls
// EnsurePortableLibm (which may restart the program once) and returns its status.
absl::Status ConfigureProcessNumerics(char** argv);

}  // namespace uavrecon::numerics

#endif  // UAVRECON_SIM_NUMERICS_NUMERICS_MODE_H_
