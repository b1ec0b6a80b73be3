#include "proto/artifact_kinds.h"

#include <array>

#include "absl/strings/str_join.h"

namespace uavrecon::proto {
namespace v1 = ::uavrecon::v1;
namespace {

constexpr std::array<ArtifactFile, 8> kArtifactFiles = {{
    {v1::CLOUD_PLY, "cloud.ply"},
    {v1::TRAJECTORY_TRUE_TUM, "trajectory_true.tum"},
    {v1::TRAJECTORY_ESTIMATED_TUM, "trajectory_est.tum"},
    {v1::METRICS_CSV, "metrics.csv"},
    {v1::NBVS_CSV, "nbvs.csv"},
    {v1::DENSE_CLOUD_PLY, "dense_cloud.ply"},
    {v1::MESH_PLY, "mesh.ply"},
    {v1::SUMMARY_JSON, "summary.json"},
}};

}  // namespace

std::span<const ArtifactFile> ArtifactFiles() { return kArtifactFiles; }

std::string ArtifactFileName(v1::ArtifactKind kind) {
  for (const ArtifactFile& file : kArtifactFiles) {
    if (file.kind == kind) return file.file_name;
  }
  return "";
}

std::optional<v1::ArtifactKind> ArtifactKindOfFileName(absl::string_view file_name) {
  for (const ArtifactFile& file : kArtifactFiles) {
    if (absl::string_view(file.file_name) == file_name) return file.kind;
  }
  return std::nullopt;
}

std::string ArtifactFileNameList() {
  return absl::StrJoin(kArtifactFiles, ", ",
                       [](std::string* out, const ArtifactFile& file) { out->append(file.file_name); });
}

}  // namespace uavrecon::proto
