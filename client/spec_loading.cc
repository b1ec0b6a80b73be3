#include "client/spec_loading.h"

#include <map>

#include "absl/strings/str_cat.h"
#include "sim/mission/result_files.h"
#include "sim/spec/advice.h"
#include "sim/spec/json.h"
#include "sim/world/mesh_loader.h"

namespace uavrecon::client {

std::filesystem::path SpecBaseDir(const std::string& path) {
  if (path == "-") return {};
  return std::filesystem::path(path).parent_path();
}

spec::ValidationOptions CliValidationOptions(const std::string& path) {
  spec::ValidationOptions options;
  options.base_dir = SpecBaseDir(path);
  options.inspect_mesh = world::InspectMeshFile;
  return options;
}

namespace {

// Every problem of `spec`, one per line, then a count line naming `path`; OK when valid.
absl::Status SpecProblems(const uavrecon::v1::MissionSpec& spec, const std::string& path, bool files_are_remote,
                          const std::filesystem::path& base_dir) {
  spec::ValidationOptions options = CliValidationOptions(path);
  if (!base_dir.empty()) options.base_dir = base_dir;
  if (files_are_remote) {
    options.check_files = false;
    options.inspect_mesh = nullptr;
  }
  const auto problems = spec::FindSpecProblems(spec, options);
  if (problems.empty()) return absl::OkStatus();
  std::string message;
  for (const auto& problem : problems) absl::StrAppend(&message, problem.message, "\n");
  absl::StrAppend(&message, problems.size(), problems.size() == 1 ? " problem" : " problems", " in ",
                  path == "-" ? "<stdin>" : path);
  return absl::InvalidArgumentError(message);
}

}  // namespace

absl::StatusOr<uavrecon::v1::MissionSpec> LoadAndValidateSpec(const std::string& path) {
  return LoadSpecWithOverrides(path, {});
}

absl::StatusOr<uavrecon::v1::MissionSpec> LoadAndValidateSpec(const std::string& path,
                                                              const std::filesystem::path& base_dir) {
  auto spec = spec::LoadMissionSpecFile(path);
  if (!spec.ok()) return spec.status();
  if (absl::Status problems = SpecProblems(*spec, path, false, base_dir); !problems.ok()) return problems;
  return spec;
}

absl::StatusOr<uavrecon::v1::MissionSpec> LoadSpecWithOverrides(const std::string& path,
                                                                 const SpecOverrides& overrides) {
  static const std::map<std::string, uavrecon::v1::PlannerStrategy> kPlanners = {
      {"helix", uavrecon::v1::HELIX},
      {"double-helix", uavrecon::v1::DOUBLE_HELIX},
      {"nbv", uavrecon::v1::DENSITY_NBV},
      {"nbv-plus", uavrecon::v1::DENSITY_NBV_PLUS},
      {"coverage", uavrecon::v1::COVERAGE_NBV},
      {"known-model", uavrecon::v1::KNOWN_MODEL_COVERAGE},
      {"external", uavrecon::v1::EXTERNAL}};
  auto spec = spec::LoadMissionSpecFile(path);
  if (!spec.ok()) return spec.status();
  if (!overrides.planner.empty()) {
    const auto it = kPlanners.find(overrides.planner);
    if (it == kPlanners.end()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--planner must be helix, double-helix, nbv, nbv-plus, coverage, known-model or external, got \"", overrides.planner, "\""));
    }
    spec->mutable_planner()->set_strategy(it->second);
  }
  if (overrides.seed >= 0) spec->set_seed(static_cast<uint64_t>(overrides.seed));
  if (overrides.max_sim_time_s > 0) spec->mutable_limits()->set_max_sim_time_s(overrides.max_sim_time_s);
  if (absl::Status problems = SpecProblems(*spec, path, overrides.files_are_remote, {}); !problems.ok()) return problems;
  return spec;
}

int PrintSpecWarnings(const uavrecon::v1::MissionSpec& spec, const std::string& path, std::ostream& out) {
  const auto warnings = spec::FindSpecWarnings(spec, CliValidationOptions(path));
  for (const auto& warning : warnings) out << "warning: " << warning.message << "\n";
  return static_cast<int>(warnings.size());
}

absl::Status WriteSpecJson(const std::filesystem::path& path, const uavrecon::v1::MissionSpec& spec) {
  absl::StatusOr<std::string> json = spec::MissionSpecToJson(spec);
  if (!json.ok()) return json.status();
  return mission::WriteFileAtomically(path, *json);
}

}  // namespace uavrecon::client
