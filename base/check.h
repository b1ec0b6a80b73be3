// UAVRECON_CHECK: preconditions that guard memory, indexing or a division, checked in every
// build type. `assert` is compiled out by NDEBUG, and the server, the CLI and the test suite
// all run Release builds, so an assert there checks nothing where it matters.
//
// A failed check is a programming error, not a user's: it prints
//   FILE:LINE: check failed: CONDITION
// on stderr and aborts, instead of reading or writing out of bounds. What a user can get wrong
// is refused earlier with an absl::Status (spec validation, admission by cost); a check only
// catches what that missed. (For the server, an abort is recorded by --max-attempts: a mission
// that brings the server down twice is FAILED, not run again.)
#ifndef UAVRECON_BASE_CHECK_H_
#define UAVRECON_BASE_CHECK_H_

#include <cstdio>
#include <cstdlib>

namespace uavrecon::base {

[[noreturn]] inline void CheckFailed(const char* file, int line, const char* condition) {
  std::fprintf(stderr, "%s:%d: check failed: %s\n", file, line, condition);
  std::fflush(stderr);
  std::abort();
}

}  // namespace uavrecon::base

#define UAVRECON_CHECK(condition)     \
  ((condition) ? static_cast<void>(0) \
               : ::uavrecon::base::CheckFailed(__FILE__, __LINE__, #condition))

#endif  // UAVRECON_BASE_CHECK_H_
