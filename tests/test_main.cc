// main() of every GoogleTest binary: glibc's portable math functions first (the process may
// restart once, sim/numerics/portable_libm.h), so that what a test measures is what the
// server and the CLI compute, on every x86-64 CPU. Then GoogleTest as gtest_main runs it.
#include <cstdio>

#include "gtest/gtest.h"
#include "sim/numerics/portable_libm.h"

int main(int argc, char** argv) {
  if (absl::Status libm = uavrecon::numerics::EnsurePortableLibm(argv); !libm.ok()) {
    std::fprintf(stderr, "warning: %s\n", std::string(libm.message()).c_str());
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
