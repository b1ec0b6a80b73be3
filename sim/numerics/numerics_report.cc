#include "sim/numerics/numerics_report.h"

#include <sys/platform/x86.h>

#include <fstream>
#include <opencv2/core/utility.hpp>
#include <string>
#include <string_view>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "base/cpu_features.h"
#include "sim/numerics/numerics_mode.h"
#include "sim/numerics/portable_libm.h"

#ifndef UAVRECON_BUILD_MARCH
#error "UAVRECON_BUILD_MARCH must name the -march of this build (sim/numerics/CMakeLists.txt)"
#endif

namespace uavrecon::numerics {
namespace {

constexpr std::string_view kPortableBuild = "x86-64-v2 -ffp-contract=off";

std::string CpuModel() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (!absl::StartsWith(line, "model name")) continue;
    const size_t colon = line.find(':');
    if (colon != std::string::npos)
      return std::string(absl::StripAsciiWhitespace(line.substr(colon + 1)));
  }
  return "unknown";
}

// The vector features that decide which kernels libraries pick, as glibc sees them (after
// GLIBC_TUNABLES masks).
std::string ActiveCpuFeatures() {
  std::string features;
  auto add = [&](bool active, const char* name) {
    if (active) absl::StrAppend(&features, features.empty() ? "" : " ", name);
  };
  add(CPU_FEATURE_ACTIVE(SSE4_2), "sse4.2");
  add(CPU_FEATURE_ACTIVE(AVX), "avx");
  add(CPU_FEATURE_ACTIVE(AVX2), "avx2");
  add(CPU_FEATURE_ACTIVE(FMA), "fma");
  add(CPU_FEATURE_ACTIVE(FMA4), "fma4");
  add(CPU_FEATURE_ACTIVE(AVX512F), "avx512f");
  return features;
}

}  // namespace

const char* BuildFlags() { return UAVRECON_BUILD_MARCH " -ffp-contract=off"; }

bool BuildIsPortable() { return BuildFlags() == kPortableBuild; }

uavrecon::v1::NumericsInfo DescribeProcessNumerics() {
  uavrecon::v1::NumericsInfo info;
  const bool portable_mode = ProcessNumericsMode() == NumericsMode::kPortable;
  info.set_portable(portable_mode && LibmIsPortable() && BuildIsPortable());
  info.set_mode(portable_mode ? "portable" : "native");
  info.set_libm(LibmVariant());
  info.set_build(BuildFlags());
  info.set_cpu(CpuModel());
  info.set_cpu_features(ActiveCpuFeatures());
  info.set_opencv_dispatch(cv::getCPUFeaturesLine());
  info.set_kernels(base::KernelIsa());
  return info;
}

}  // namespace uavrecon::numerics
