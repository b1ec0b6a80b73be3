// The one table of a mission's result files: each ArtifactKind (service.proto) and the file
// name it has in a result folder (sim/mission's WriteResultDirectory, ReadResultFolder), in the
// server's store (storage/), in the HTTP gateway's artifact URLs and, without its extension,
// in `uavrecon fetch --artifact`. Next to the generated code so that every library that knows
// the kinds reaches it without depending on another.
#ifndef UAVRECON_PROTO_ARTIFACT_KINDS_H_
#define UAVRECON_PROTO_ARTIFACT_KINDS_H_

#include <optional>
#include <span>
#include <string>

#include "absl/strings/string_view.h"
#include "uavrecon/v1/service.pb.h"

namespace uavrecon::proto {

struct ArtifactFile {
  uavrecon::v1::ArtifactKind kind;
  const char* file_name;  // "cloud.ply", ...
};

// Every kind that has a file, in the order a result folder is written (the summary last).
std::span<const ArtifactFile> ArtifactFiles();

// The file name of `kind`; "" for ARTIFACT_KIND_UNSPECIFIED or a value that is no kind.
std::string ArtifactFileName(uavrecon::v1::ArtifactKind kind);

// The kind whose file is `file_name` (exactly, "cloud.ply"); nullopt for any other name.
std::optional<uavrecon::v1::ArtifactKind> ArtifactKindOfFileName(absl::string_view file_name);

// The file names joined with ", " ("cloud.ply, trajectory_true.tum, ..."), for messages.
std::string ArtifactFileNameList();

}  // namespace uavrecon::proto

#endif  // UAVRECON_PROTO_ARTIFACT_KINDS_H_
