// A result folder as one unit: the six files WriteResultDirectory writes, plus spec.json and
// labels.json when present. Read by whoever moves results between machines: the server's
// `--import`, and `uavrecon import`, which sends the same files over the ImportMission RPC.
#ifndef UAVRECON_SIM_MISSION_RESULT_FOLDER_H_
#define UAVRECON_SIM_MISSION_RESULT_FOLDER_H_

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "uavrecon/v1/mission.pb.h"
#include "uavrecon/v1/service.pb.h"

namespace uavrecon::mission {

// The file name of an artifact kind in a result folder ("cloud.ply", "summary.json", ...);
// "" for a kind that has no file.
std::string ResultFileName(uavrecon::v1::ArtifactKind kind);

// Every kind a result folder can hold, in the order WriteResultDirectory writes them.
std::vector<uavrecon::v1::ArtifactKind> ResultFileKinds();

struct ResultFolder {
  std::optional<uavrecon::v1::MissionSpec> spec;                    // spec.json, when present
  std::map<std::string, std::string> labels;                        // labels.json, when present
  std::vector<std::pair<uavrecon::v1::ArtifactKind, std::string>> files;  // kind, bytes
};

// Reads `dir`. summary.json and cloud.ply are required (NOT_FOUND naming the file); a spec.json
// that does not load or a labels.json that is not a JSON object of strings is INVALID_ARGUMENT
// naming the file. The files' contents are not parsed here.
absl::StatusOr<ResultFolder> ReadResultFolder(const std::filesystem::path& dir);

// The mission id for a folder: its name in lower case with other characters as '-', at most
// 63 characters ("density-nbv", "Seed 1" -> "seed-1", "out/helix/seed-1/" -> "seed-1").
std::string MissionIdForResultFolder(const std::filesystem::path& dir);

// labels.json's contents for `labels` (a JSON object, keys sorted).
std::string LabelsJsonBytes(const std::map<std::string, std::string>& labels);

}  // namespace uavrecon::mission

#endif  // UAVRECON_SIM_MISSION_RESULT_FOLDER_H_
