// Artifact files on disk: durable atomic writes and SHA-256 digests.
#ifndef UAVRECON_STORAGE_ARTIFACT_FILES_H_
#define UAVRECON_STORAGE_ARTIFACT_FILES_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include "absl/strings/string_view.h"

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "proto/digest.h"

namespace uavrecon::storage {

// The artifact digests (proto/digest.h: shared with the client, which checks downloads).
using proto::Sha256Hex;
using proto::Sha256OfFile;

// Writes `bytes` to `path` so that after a crash the file is either absent, the old content,
// or the whole new content: `path.tmp` is written and fsynced, renamed over `path`, and the
// folder is fsynced so the rename itself survives power loss. INTERNAL with the OS error.
absl::Status WriteFileDurably(const std::filesystem::path& path, absl::string_view bytes);

// Fsyncs a folder (makes renames and creations in it durable).
absl::Status SyncDirectory(const std::filesystem::path& dir);

}  // namespace uavrecon::storage

#endif  // UAVRECON_STORAGE_ARTIFACT_FILES_H_
