#include "client/spec_loading.h"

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

}  // namespace uavrecon::client
