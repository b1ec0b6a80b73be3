#include "client/spec_loading.h"

#include <map>

#include "absl/strings/str_cat.h"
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

absl::StatusOr<uavrecon::v1::MissionSpec> LoadAndValidateSpec(const std::string& path) {
  auto loaded = spec::LoadMissionSpecFile(path);
  if (!loaded.ok()) return loaded.status();
  const auto problems = spec::FindSpecProblems(*loaded, CliValidationOptions(path));
  if (problems.empty()) return loaded;
  std::string message;
  for (const auto& problem : problems) absl::StrAppend(&message, problem.message, "\n");
  absl::StrAppend(&message, problems.size(), problems.size() == 1 ? " problem" : " problems", " in ",
                  path == "-" ? "<stdin>" : path);
  return absl::InvalidArgumentError(message);
}

absl::Status ApplyPlannerFlag(const std::string& planner, uavrecon::v1::MissionSpec* spec) {
  static const std::map<std::string, uavrecon::v1::PlannerStrategy> kPlanners = {
      {"helix", uavrecon::v1::HELIX},
      {"double-helix", uavrecon::v1::DOUBLE_HELIX},
      {"nbv", uavrecon::v1::DENSITY_NBV},
      {"nbv-plus", uavrecon::v1::DENSITY_NBV_PLUS}};
  if (planner.empty()) return absl::OkStatus();
  const auto it = kPlanners.find(planner);
  if (it == kPlanners.end()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--planner must be helix, double-helix, nbv or nbv-plus, got \"", planner, "\""));
  }
  spec->mutable_planner()->set_strategy(it->second);
  return absl::OkStatus();
}

}  // namespace uavrecon::client
