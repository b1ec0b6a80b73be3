#include "sim/numerics/portable_libm.h"

#include <sys/platform/x86.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"

namespace uavrecon::numerics {
namespace {

constexpr char kTunablesVariable[] = "GLIBC_TUNABLES";
constexpr char kHwcapsTunable[] = "glibc.cpu.hwcaps";
// Set in the environment of the re-executed process, so that it never re-executes again.
constexpr char kReexecMarker[] = "UAVRECON_PORTABLE_LIBM_REEXEC";
constexpr const char* kMasks[] = {"-FMA", "-FMA4"};

}  // namespace

std::string PortableGlibcTunables(std::string_view existing) {
  std::vector<std::string> tunables;
  if (!existing.empty())
    tunables = absl::StrSplit(absl::string_view(existing.data(), existing.size()), ':');
  bool found = false;
  for (std::string& tunable : tunables) {
    const size_t equals = tunable.find('=');
    if (equals == std::string::npos || tunable.substr(0, equals) != kHwcapsTunable) continue;
    found = true;
    std::vector<std::string> masks;
    if (equals + 1 < tunable.size()) masks = absl::StrSplit(tunable.substr(equals + 1), ',');
    for (const char* mask : kMasks) {
      if (std::find(masks.begin(), masks.end(), mask) == masks.end()) masks.push_back(mask);
    }
    tunable = absl::StrCat(kHwcapsTunable, "=", absl::StrJoin(masks, ","));
  }
  if (!found) tunables.push_back(absl::StrCat(kHwcapsTunable, "=", absl::StrJoin(kMasks, ",")));
  return absl::StrJoin(tunables, ":");
}

bool LibmIsPortable() { return !CPU_FEATURE_ACTIVE(FMA) && !CPU_FEATURE_ACTIVE(FMA4); }

std::string LibmVariant() { return LibmIsPortable() ? "sse2" : "fma"; }

absl::Status EnsurePortableLibm(char** argv) {
  const bool reexecuted = std::getenv(kReexecMarker) != nullptr;
  if (LibmIsPortable()) {
    if (reexecuted) unsetenv(kReexecMarker);  // children decide for themselves
    return absl::OkStatus();
  }
  const char* existing = std::getenv(kTunablesVariable);
  const std::string tunables = PortableGlibcTunables(existing != nullptr ? existing : "");
  if (reexecuted) {
    return absl::FailedPreconditionError(absl::StrCat(
        "glibc still selects its FMA math functions after a restart with ", kTunablesVariable, "=",
        tunables, ": results of this process are specific to this CPU"));
  }
  if (argv == nullptr || argv[0] == nullptr) {
    return absl::FailedPreconditionError("cannot restart without argv: libm stays this CPU's");
  }
  setenv(kTunablesVariable, tunables.c_str(), 1);
  setenv(kReexecMarker, "1", 1);
  execv("/proc/self/exe", argv);
  const int error = errno;  // only reached when exec failed
  unsetenv(kReexecMarker);
  return absl::FailedPreconditionError(
      absl::StrCat("cannot restart with ", kTunablesVariable, "=", tunables, " (",
                   std::strerror(error), "): results of this process are specific to this CPU"));
}

}  // namespace uavrecon::numerics
