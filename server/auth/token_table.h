// Bearer tokens and what each may do (docs/service.md, "Security"). The server reads them from
// `--auth-tokens FILE`; gRPC calls carry one as `authorization: Bearer TOKEN` metadata, HTTP
// requests as the `Authorization: Bearer TOKEN` header (RFC 6750 section 2.1).
//
// File format, one token per line:
//     # comment
//     TOKEN ROLE        ROLE is `read` (look at missions, files, events, compare) or `full`
//                       (also create, cancel, delete, import)
// TOKEN: 16 to 512 characters of RFC 6750's b64token alphabet (A-Z a-z 0-9 - . _ ~ + / =).
// Only SHA-256 digests of the tokens are kept, and a presented token is compared against
// every digest with a constant-time comparison.
#ifndef UAVRECON_SERVER_AUTH_TOKEN_TABLE_H_
#define UAVRECON_SERVER_AUTH_TOKEN_TABLE_H_

#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace uavrecon::server::auth {

enum class Access { kRead, kFull };

class TokenTable {
 public:
  // INVALID_ARGUMENT naming `source`:LINE for a malformed line, an unknown role, a token too
  // short, too long or with characters outside the alphabet, a token listed twice, or no token
  // at all.
  static absl::StatusOr<TokenTable> Parse(absl::string_view text, absl::string_view source);
  // Parse of the file's content; NOT_FOUND when it cannot be read.
  static absl::StatusOr<TokenTable> Load(const std::filesystem::path& file);

  // `authorization`: the header or metadata value as received ("" when absent). OK when it is
  // "Bearer TOKEN" (the scheme case-insensitive) for a listed token whose role grants `needed`;
  // UNAUTHENTICATED when missing, malformed or unknown; PERMISSION_DENIED for a `read` token
  // asking for kFull. Messages never echo the token.
  absl::Status Authorize(absl::string_view authorization, Access needed) const;

  size_t size() const { return tokens_.size(); }

 private:
  struct Entry {
    std::array<uint8_t, 32> sha256;
    Access access;
  };
  std::vector<Entry> tokens_;
};

}  // namespace uavrecon::server::auth

#endif  // UAVRECON_SERVER_AUTH_TOKEN_TABLE_H_
