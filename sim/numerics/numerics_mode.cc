#include "sim/numerics/numerics_mode.h"

#include <cstdlib>

#include "absl/strings/str_cat.h"
#include "sim/numerics/portable_libm.h"

namespace uavrecon::numerics {
namespace {

constexpr char kModeVariable[] = "UAVRECON_NUMERICS";

std::string_view ModeValue() {
  const char* value = std::getenv(kModeVariable);
  return value != nullptr ? value : "";
}

}  // namespace

absl::StatusOr<NumericsMode> ParseNumericsMode(std::string_view value) {
  if (value.empty() || value == "portable") return NumericsMode::kPortable;
  if (value == "native") return NumericsMode::kNative;
  return absl::InvalidArgumentError(absl::StrCat(kModeVariable, " must be portable or native, got '",
                                                 absl::string_view(value.data(), value.size()), "'"));
}

NumericsMode ProcessNumericsMode() {
  static const NumericsMode mode = ParseNumericsMode(ModeValue()).value_or(NumericsMode::kPortable);
  return mode;
}

absl::Status ConfigureProcessNumerics(char** argv) {
  auto mode = ParseNumericsMode(ModeValue());
  if (!mode.ok()) return mode.status();
  if (*mode == NumericsMode::kNative) return absl::OkStatus();
  return EnsurePortableLibm(argv);
}

}  // namespace uavrecon::numerics
