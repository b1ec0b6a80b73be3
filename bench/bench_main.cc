// main() of every benchmark program: glibc's portable math functions first (the process may
// restart once, sim/numerics/portable_libm.h), so that what is timed is what the server and
// the CLI run. Then Google Benchmark as BENCHMARK_MAIN() would.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "sim/numerics/numerics_mode.h"

int main(int argc, char** argv) {
  if (absl::Status numerics = uavrecon::numerics::ConfigureProcessNumerics(argv); !numerics.ok()) {
    std::fprintf(stderr, "%s\n", std::string(numerics.message()).c_str());
    if (numerics.code() == absl::StatusCode::kInvalidArgument) return 2;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
