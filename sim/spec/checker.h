// The problem collector behind every spec rule: each check adds a sentence naming the field
// path and the value. Internal to sim/spec (validate.cc, section_rules.cc).
#ifndef UAVRECON_SIM_SPEC_CHECKER_H_
#define UAVRECON_SIM_SPEC_CHECKER_H_

#include <cmath>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "sim/spec/cost.h"
#include "sim/spec/validate.h"

namespace uavrecon::spec::internal {

// A number as the problems print it (NaN and infinities by name).
inline std::string Num(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "Infinity" : "-Infinity";
  return absl::StrFormat("%.10g", value);
}

// camera.width_px and camera.height_px must lie in [kMinCameraSide_px, kMaxCameraSide_px].
constexpr int kMinCameraSide_px = 16;
constexpr int kMaxCameraSide_px = 4096;

class Checker {
 public:
  explicit Checker(std::vector<SpecProblem>* problems) : problems_(problems) {}

  void Add(const std::string& path, const std::string& sentence) {
    problems_->push_back({path, absl::StrCat(path, " ", sentence)});
  }

  // Each returns whether the value passed, so cross-field checks can skip broken inputs.
  bool Finite(const std::string& path, double value) {
    if (std::isfinite(value)) return true;
    Add(path, absl::StrCat("must be a finite number, got ", Num(value)));
    return false;
  }
  bool Positive(const std::string& path, double value) {
    if (!Finite(path, value)) return false;
    if (value > 0) return true;
    Add(path, absl::StrCat("must be > 0, got ", Num(value)));
    return false;
  }
  bool NonNegative(const std::string& path, double value) {
    if (!Finite(path, value)) return false;
    if (value >= 0) return true;
    Add(path, absl::StrCat("must be >= 0, got ", Num(value)));
    return false;
  }
  // Inclusive range.
  bool InRange(const std::string& path, double value, double low, double high) {
    if (!Finite(path, value)) return false;
    if (value >= low && value <= high) return true;
    Add(path, absl::StrCat("must be in [", Num(low), ", ", Num(high), "], got ", Num(value)));
    return false;
  }
  // Range open at the low end: (low, high].
  bool AboveUpTo(const std::string& path, double value, double low, double high) {
    if (!Finite(path, value)) return false;
    if (value > low && value <= high) return true;
    Add(path, absl::StrCat("must be in (", Num(low), ", ", Num(high), "], got ", Num(value)));
    return false;
  }
  bool IntInRange(const std::string& path, long long value, long long low, long long high) {
    if (value >= low && value <= high) return true;
    Add(path, absl::StrCat("must be in [", low, ", ", high, "], got ", value));
    return false;
  }
  bool FiniteVector(const std::string& path, const uavrecon::v1::Vector3& v) {
    const bool x = Finite(path + ".x", v.x());
    const bool y = Finite(path + ".y", v.y());
    const bool z = Finite(path + ".z", v.z());
    return x && y && z;
  }
  template <typename IsValidFn, typename NameFn>
  bool EnumSet(const std::string& path, int value, IsValidFn is_valid, NameFn name) {
    if (value != 0 && is_valid(value)) return true;
    if (value == 0) {
      Add(path, absl::StrCat("must be set, got ", name(value)));
    } else {
      Add(path, absl::StrCat("has no value numbered ", value));
    }
    return false;
  }

 private:
  std::vector<SpecProblem>* problems_;
};


// OK, or INVALID_ARGUMENT holding one problem per line.
absl::Status ProblemsToStatus(const std::vector<SpecProblem>& problems);

// The field rules of one section (section_rules.cc). Cross-section rules are validate.cc's.
void CheckVehicle(Checker& check, const uavrecon::v1::VehicleSpec& vehicle);
void CheckCamera(Checker& check, const uavrecon::v1::CameraSpec& camera);
void CheckSlam(Checker& check, const uavrecon::v1::SlamSpec& slam);
void CheckDense(Checker& check, const uavrecon::v1::DenseSpec& dense);
void CheckPlanner(Checker& check, const uavrecon::v1::PlannerSpec& planner);

// Admission by cost (cost.cc): the estimate of `spec` against `limits`, naming the field to
// change. `surface_area_m2` < 0 (unknown) skips the ground-truth check.
void CheckCost(Checker& check, const uavrecon::v1::MissionSpec& spec, double surface_area_m2,
               const CostLimits& limits);

}  // namespace uavrecon::spec::internal

#endif  // UAVRECON_SIM_SPEC_CHECKER_H_
