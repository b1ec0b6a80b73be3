// main() of every benchmark program: glibc's portable math functions first (the process may
// restart once, sim/numerics/portable_libm.h), so that what is timed is what the server and
// the CLI run. Then Google Benchmark as BENCHMARK_MAIN() would.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "sim/numerics/portable_libm.h"

int main(int argc, char** argv) {
  if (absl::Status libm = uavrecon::numerics::EnsurePortableLibm(argv); !libm.ok()) {
    std::fprintf(stderr, "warning: %s\n", std::string(libm.message()).c_str());
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
