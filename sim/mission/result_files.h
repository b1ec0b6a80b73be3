// The files of a mission result (docs/architecture.md, "Formats of a result folder"):
//   cloud.ply            binary little-endian PLY: float x y z, int observations
//   trajectory_true.tum  TUM format `t x y z qx qy qz qw` (left camera, world frame)
//   trajectory_est.tum   the same for SLAM's estimate (frames with a pose only)
//   metrics.csv          header row, one row per metrics sample; no wall-clock columns, so
//                        a rerun of the same spec gives the same bytes
//   nbvs.csv             one row per planned NBV with its plan round
//   dense_cloud.ply      the dense model's points (spec.dense; absent when it is off): binary
//                        little-endian PLY, float x y z nx ny nz
//   mesh.ply             its triangle mesh: float x y z nx ny nz per vertex, faces as
//                        uchar-counted int vertex_indices (counter-clockwise from outside)
//   summary.json         protobuf JSON of MissionSummary (includes wall time)
// Every file is written atomically: a temporary file in the same folder, fsync, rename.
#ifndef UAVRECON_SIM_MISSION_RESULT_FILES_H_
#define UAVRECON_SIM_MISSION_RESULT_FILES_H_

#include <filesystem>
#include <istream>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "sim/mission/mission_result.h"
#include "uavrecon/v1/service.pb.h"

namespace uavrecon::mission {

// Writes `bytes` to `path` atomically. INTERNAL with the OS error when it cannot.
absl::Status WriteFileAtomically(const std::filesystem::path& path, const std::string& bytes);

std::string PlyBytes(std::span<const CloudPoint> cloud);
std::string DenseCloudPlyBytes(const dense::DenseCloud& cloud);
std::string MeshPlyBytes(const dense::DenseMesh& mesh);
std::string TumBytes(std::span<const TimedPose> trajectory);
std::string MetricsCsvBytes(std::span<const uavrecon::v1::MetricsSample> metrics);
std::string NbvsCsvBytes(std::span<const uavrecon::v1::NbvPlan> plans);
// INTERNAL when protobuf cannot print the summary (proto/json.h).
absl::StatusOr<std::string> SummaryJsonBytes(const uavrecon::v1::MissionSummary& summary);

struct ResultFileBytes {
  uavrecon::v1::ArtifactKind kind;
  std::string bytes;
};
// The contents of every result file of `result`, the summary last: what WriteResultDirectory
// writes and what the server stores. INTERNAL when the summary cannot be printed.
absl::StatusOr<std::vector<ResultFileBytes>> ResultFilesOf(const MissionResult& result);

// Creates `dir` if needed and writes the files of ResultFilesOf.
absl::Status WriteResultDirectory(const std::filesystem::path& dir, const MissionResult& result);

// Reads a PLY point cloud with float x, y, z (binary little-endian or ASCII), and an optional
// int/uint/uchar `observations` property. NOT_FOUND for a missing file, INVALID_ARGUMENT with
// the reason for anything else it cannot read (truncated, wrong format). Never crashes.
absl::StatusOr<std::vector<CloudPoint>> ReadPlyCloud(const std::filesystem::path& path);
// The same from a stream or from bytes already in memory (an upload); `name` goes into errors.
absl::StatusOr<std::vector<CloudPoint>> ParsePlyCloud(std::istream& stream, const std::string& name);
absl::StatusOr<std::vector<CloudPoint>> ParsePlyCloudBytes(const std::string& bytes, const std::string& name);

// Reads summary.json as written by SummaryJsonBytes. NOT_FOUND for a missing file,
// INVALID_ARGUMENT naming the file when it does not parse.
absl::StatusOr<uavrecon::v1::MissionSummary> ReadSummaryJson(const std::filesystem::path& path);
// The same from JSON text; INVALID_ARGUMENT naming `name` when it does not parse.
absl::StatusOr<uavrecon::v1::MissionSummary> ParseSummaryJson(const std::string& text, const std::string& name);

// The sim time, map points, recall and precision columns of a metrics.csv written by
// MetricsCsvBytes, and by name the path length and the dense columns (absent in older files);
// the other columns are left at zero; rows that do not parse are skipped.
std::vector<uavrecon::v1::MetricsSample> ParseMetricsCsv(const std::string& text);

// How a mission that ended for `reason` is recorded (the rule RunMission applies): COLLISION,
// SLAM_LOST, MAX_WALL_TIME and INTERNAL_ERROR are FAILED, CANCELLED_BY_USER is CANCELLED,
// every other ending SUCCEEDED. For result folders, which hold a summary but no state.
uavrecon::v1::Mission::State MissionStateFor(uavrecon::v1::TerminationReason reason);

}  // namespace uavrecon::mission

#endif  // UAVRECON_SIM_MISSION_RESULT_FILES_H_
