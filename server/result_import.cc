#include "server/result_import.h"

#include <fstream>
#include <sstream>
#include <vector>

#include "absl/strings/str_cat.h"
#include "sim/mission/result_files.h"
#include "sim/mission/result_folder.h"
#include "sim/spec/defaults.h"
#include "sim/spec/json.h"

namespace uavrecon::server {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;
absl::StatusOr<ImportedResults> ReadResultDirectory(const fs::path& dir, std::string mission_id) {
  absl::StatusOr<mission::ResultFolder> folder = mission::ReadResultFolder(dir);
  if (!folder.ok()) return folder.status();
  ImportedResults results;
  results.mission_id = mission_id.empty() ? mission::MissionIdForResultFolder(dir) : std::move(mission_id);
  results.spec = std::move(folder->spec);
  results.labels = std::move(folder->labels);
  results.labels["imported_from"] = fs::absolute(dir).lexically_normal().string().substr(0, 256);
  for (auto& [kind, bytes] : folder->files) results.artifacts.push_back({kind, std::move(bytes)});
  return results;
}

absl::StatusOr<v1::Mission> StoreImportedResults(storage::MissionRepository& repository, const ImportedResults& results) {
  if (absl::Status s = storage::ValidateMissionId(results.mission_id); !s.ok()) return s;
  const storage::ArtifactContent* summary_file = nullptr;
  const storage::ArtifactContent* cloud_file = nullptr;
  for (const storage::ArtifactContent& artifact : results.artifacts) {
    if (artifact.kind == v1::SUMMARY_JSON) summary_file = &artifact;
    if (artifact.kind == v1::CLOUD_PLY) cloud_file = &artifact;
  }
  if (summary_file == nullptr) return absl::InvalidArgumentError("artifacts: SUMMARY_JSON (summary.json) is required");
  if (cloud_file == nullptr) return absl::InvalidArgumentError("artifacts: CLOUD_PLY (cloud.ply) is required");
  absl::StatusOr<v1::MissionSummary> summary = mission::ParseSummaryJson(summary_file->bytes, "summary.json");
  if (!summary.ok()) return summary.status();
  // The cloud must be a readable PLY (the viewer and Compare read it).
  if (auto cloud = mission::ParsePlyCloudBytes(cloud_file->bytes, "cloud.ply"); !cloud.ok()) return cloud.status();

  v1::Mission mission;
  if (results.spec.has_value()) {
    *mission.mutable_spec() = *results.spec;
  } else {
    *mission.mutable_spec() = spec::DefaultMissionSpec();
    mission.mutable_spec()->set_display_name(absl::StrCat("imported ", results.mission_id));
  }
  for (const auto& [key, value] : results.labels) (*mission.mutable_labels())[key] = value;

  absl::StatusOr<storage::CreateOutcome> created = repository.CreateMission(mission, results.mission_id, "");
  if (!created.ok()) return created.status();
  if (absl::StatusOr<v1::Mission> started = repository.StartAttempt(results.mission_id); !started.ok()) {
    return started.status();
  }
  const v1::Mission::State state = mission::MissionStateFor(summary->termination_reason());
  v1::MissionEvent completion;
  completion.set_sequence(1);
  completion.set_sim_time_s(summary->sim_time_s());
  completion.mutable_completion()->set_state(state);
  *completion.mutable_completion()->mutable_summary() = *summary;
  const std::string error = state == v1::Mission::FAILED ? summary->message() : "";
  completion.mutable_completion()->set_error(error);
  const std::vector<v1::MissionEvent> events = {completion};
  return repository.FinishMission(results.mission_id, state, error, &*summary, results.artifacts, events);
}

absl::StatusOr<std::string> ImportResultDirectory(storage::MissionRepository& repository, const fs::path& dir,
                                                  std::string mission_id) {
  absl::StatusOr<ImportedResults> results = ReadResultDirectory(dir, std::move(mission_id));
  if (!results.ok()) return results.status();
  absl::StatusOr<v1::Mission> stored = StoreImportedResults(repository, *results);
  if (!stored.ok()) return stored.status();
  return stored->name();
}

}  // namespace uavrecon::server
