#include "server/result_import.h"

#include <fstream>
#include <sstream>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "sim/mission/result_files.h"
#include "sim/spec/defaults.h"
#include "sim/spec/json.h"

namespace uavrecon::server {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;
namespace {

absl::StatusOr<std::string> ReadWholeFile(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return absl::NotFoundError(absl::StrCat("cannot read ", path.string()));
  std::ostringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

}  // namespace

std::string MissionIdForFolder(const fs::path& dir) {
  std::string name = fs::path(dir).lexically_normal().filename().string();
  if (name.empty()) name = fs::path(dir).lexically_normal().parent_path().filename().string();
  std::string id;
  for (char c : name) {
    const char lower = absl::ascii_tolower(static_cast<unsigned char>(c));
    const bool keep = absl::ascii_isdigit(lower) || (lower >= 'a' && lower <= 'z');
    if (keep) id += lower;
    else if (!id.empty() && id.back() != '-') id += '-';
  }
  while (!id.empty() && id.back() == '-') id.pop_back();
  if (id.size() > 63) id.resize(63);
  return id.empty() ? "imported" : id;
}

absl::StatusOr<std::string> ImportResultDirectory(storage::MissionRepository& repository, const fs::path& dir,
                                                  std::string mission_id) {
  if (!fs::is_directory(dir)) return absl::NotFoundError(absl::StrCat("result folder ", dir.string(), " does not exist"));
  if (mission_id.empty()) mission_id = MissionIdForFolder(dir);
  if (absl::Status s = storage::ValidateMissionId(mission_id); !s.ok()) return s;

  absl::StatusOr<v1::MissionSummary> summary = mission::ReadSummaryJson(dir / "summary.json");
  if (!summary.ok()) return summary.status();
  // The cloud must be a readable PLY (the viewer and Compare read it).
  if (absl::StatusOr<std::vector<mission::CloudPoint>> cloud = mission::ReadPlyCloud(dir / "cloud.ply"); !cloud.ok()) {
    return cloud.status();
  }
  v1::Mission mission;
  if (fs::exists(dir / "spec.json")) {
    absl::StatusOr<v1::MissionSpec> spec = spec::LoadMissionSpecFile((dir / "spec.json").string());
    if (!spec.ok()) return spec.status();
    *mission.mutable_spec() = *spec;
  } else {
    *mission.mutable_spec() = spec::DefaultMissionSpec();
    mission.mutable_spec()->set_display_name(absl::StrCat("imported from ", dir.filename().string()));
  }
  (*mission.mutable_labels())["imported_from"] = fs::absolute(dir).lexically_normal().string().substr(0, 256);

  std::vector<storage::ArtifactContent> artifacts;
  for (v1::ArtifactKind kind : {v1::CLOUD_PLY, v1::TRAJECTORY_TRUE_TUM, v1::TRAJECTORY_ESTIMATED_TUM, v1::METRICS_CSV,
                                v1::NBVS_CSV, v1::SUMMARY_JSON}) {
    const fs::path path = dir / storage::ArtifactFileName(kind);
    if (!fs::exists(path)) continue;
    absl::StatusOr<std::string> bytes = ReadWholeFile(path);
    if (!bytes.ok()) return bytes.status();
    artifacts.push_back({kind, *std::move(bytes)});
  }

  absl::StatusOr<storage::CreateOutcome> created = repository.CreateMission(mission, mission_id, "");
  if (!created.ok()) return created.status();
  if (absl::StatusOr<v1::Mission> started = repository.StartAttempt(mission_id); !started.ok()) return started.status();
  const v1::Mission::State state = mission::MissionStateFor(summary->termination_reason());
  v1::MissionEvent completion;
  completion.set_sequence(1);
  completion.set_sim_time_s(summary->sim_time_s());
  completion.mutable_completion()->set_state(state);
  *completion.mutable_completion()->mutable_summary() = *summary;
  const std::string error = state == v1::Mission::FAILED ? summary->message() : "";
  completion.mutable_completion()->set_error(error);
  const std::vector<v1::MissionEvent> events = {completion};
  absl::StatusOr<v1::Mission> finished = repository.FinishMission(mission_id, state, error, &*summary, artifacts, events);
  if (!finished.ok()) return finished.status();
  return finished->name();
}

}  // namespace uavrecon::server
