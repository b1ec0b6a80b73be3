// Loads result folders written by `uavrecon run` or `uavrecon experiment` (or by a sweep task
// on a cluster) into the server's store as ended missions, so the viewer, List and Compare see
// them. The folder must hold summary.json and cloud.ply; the other result files and spec.json
// are taken when present.
#ifndef UAVRECON_SERVER_RESULT_IMPORT_H_
#define UAVRECON_SERVER_RESULT_IMPORT_H_

#include <filesystem>
#include <string>

#include "absl/status/statusor.h"
#include "storage/mission_repository.h"

namespace uavrecon::server {

// `mission_id` empty: derived from the folder's name (lower case, other characters as '-').
// Returns the mission's name. NOT_FOUND / INVALID_ARGUMENT naming the file that is missing or
// unreadable; ALREADY_EXISTS when the id is taken. Nothing is stored on error.
absl::StatusOr<std::string> ImportResultDirectory(storage::MissionRepository& repository,
                                                  const std::filesystem::path& dir, std::string mission_id = "");

// The mission id derived from a folder name ("density-nbv", "Seed 1" -> "seed-1").
std::string MissionIdForFolder(const std::filesystem::path& dir);

}  // namespace uavrecon::server

#endif  // UAVRECON_SERVER_RESULT_IMPORT_H_
