// main() of every GoogleTest binary: glibc's portable math functions first (the process may
// restart once, sim/numerics/portable_libm.h), so that what a test measures is what the
// server and the CLI compute, on every x86-64 CPU. Then GoogleTest as gtest_main runs it.
#include <cstdio>

#include "gtest/gtest.h"
#include "sim/numerics/numerics_mode.h"

int main(int argc, char** argv) {
  if (absl::Status numerics = uavrecon::numerics::ConfigureProcessNumerics(argv); !numerics.ok()) {
    std::fprintf(stderr, "%s\n", std::string(numerics.message()).c_str());
    if (numerics.code() == absl::StatusCode::kInvalidArgument) return 2;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
