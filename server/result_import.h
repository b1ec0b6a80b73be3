// Stores missions that ran elsewhere as ended missions, so the viewer, List, Compare and sweep
// reports see them: result folders written by `uavrecon run`, `uavrecon experiment` or a sweep
// task (`uavrecon-server --import DIR`), and the same files sent over the ImportMission RPC
// (`uavrecon import DIR`). A folder must hold summary.json and cloud.ply; the other result
// files, spec.json and labels.json (a JSON object of string labels) are taken when present.
#ifndef UAVRECON_SERVER_RESULT_IMPORT_H_
#define UAVRECON_SERVER_RESULT_IMPORT_H_

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "storage/mission_repository.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::server {

// One mission's results, as read from a folder or received in an ImportMission request.
struct ImportedResults {
  std::string mission_id;
  std::optional<uavrecon::v1::MissionSpec> spec;  // unset: the default spec
  std::map<std::string, std::string> labels;
  std::vector<storage::ArtifactContent> artifacts;  // must hold SUMMARY_JSON and CLOUD_PLY
};

// Parses the summary and the cloud (INVALID_ARGUMENT naming the file otherwise), then creates
// the mission and finishes it in the state the summary's termination reason gives, with one
// completion event. ALREADY_EXISTS when the id is taken. Nothing is stored on error.
absl::StatusOr<uavrecon::v1::Mission> StoreImportedResults(storage::MissionRepository& repository,
                                                           const ImportedResults& results);

// Reads a result folder. `mission_id` empty: derived from the folder's name. Adds the label
// imported_from=<absolute folder>. NOT_FOUND / INVALID_ARGUMENT naming the file that is missing
// or unreadable.
absl::StatusOr<ImportedResults> ReadResultDirectory(const std::filesystem::path& dir, std::string mission_id = "");

// ReadResultDirectory then StoreImportedResults; returns the mission's name.
absl::StatusOr<std::string> ImportResultDirectory(storage::MissionRepository& repository,
                                                  const std::filesystem::path& dir, std::string mission_id = "");

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_RESULT_IMPORT_H_
