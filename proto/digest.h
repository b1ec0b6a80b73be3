// The SHA-256 digest of artifact bytes as the API carries it (FileChunk.sha256, the HTTP
// X-Content-SHA256 header): lower-case hex. Here so that the store that computes it and the
// client that checks a download against it share one implementation (OpenSSL's EVP).
#ifndef UAVRECON_PROTO_DIGEST_H_
#define UAVRECON_PROTO_DIGEST_H_

#include <filesystem>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace uavrecon::proto {

// Lower-case hex SHA-256 of `bytes`.
std::string Sha256Hex(absl::string_view bytes);

// Lower-case hex SHA-256 of a file's content, read in 64 KiB blocks; NOT_FOUND when it cannot
// be opened.
absl::StatusOr<std::string> Sha256OfFile(const std::filesystem::path& path);

}  // namespace uavrecon::proto

#endif  // UAVRECON_PROTO_DIGEST_H_
