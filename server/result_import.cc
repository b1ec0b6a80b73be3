#include "server/result_import.h"

#include <fstream>
#include <sstream>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "google/protobuf/util/json_util.h"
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

// How a mission ended, from its summary (the result folder has no state of its own).
v1::Mission::State StateFor(const v1::MissionSummary& summary) {
  switch (summary.termination_reason()) {
    case v1::COLLISION:
    case v1::SLAM_LOST:
    case v1::MAX_WALL_TIME:
    case v1::INTERNAL_ERROR: return v1::Mission::FAILED;
    case v1::CANCELLED_BY_USER: return v1::Mission::CANCELLED;
    default: return v1::Mission::SUCCEEDED;
  }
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

  absl::StatusOr<std::string> summary_text = ReadWholeFile(dir / "summary.json");
  if (!summary_text.ok()) return summary_text.status();
  v1::MissionSummary summary;
  if (auto parsed = google::protobuf::util::JsonStringToMessage(*summary_text, &summary); !parsed.ok()) {
    return absl::InvalidArgumentError(absl::StrCat((dir / "summary.json").string(), ": ", parsed.message().as_string()));
  }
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
  const v1::Mission::State state = StateFor(summary);
  v1::MissionEvent completion;
  completion.set_sequence(1);
  completion.set_sim_time_s(summary.sim_time_s());
  completion.mutable_completion()->set_state(state);
  *completion.mutable_completion()->mutable_summary() = summary;
  const std::string error = state == v1::Mission::FAILED ? summary.message() : "";
  completion.mutable_completion()->set_error(error);
  const std::vector<v1::MissionEvent> events = {completion};
  absl::StatusOr<v1::Mission> finished = repository.FinishMission(mission_id, state, error, &summary, artifacts, events);
  if (!finished.ok()) return finished.status();
  return finished->name();
}

}  // namespace uavrecon::server
