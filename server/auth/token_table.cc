#include "server/auth/token_table.h"

#include <openssl/crypto.h>
#include <openssl/sha.h>

#include <fstream>
#include <sstream>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace uavrecon::server::auth {
namespace {

constexpr size_t kMinTokenLength = 16;
constexpr size_t kMaxTokenLength = 512;

bool InAlphabet(char c) {
  return absl::ascii_isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_' ||
         c == '~' || c == '+' || c == '/' || c == '=';
}

std::array<uint8_t, 32> Digest(absl::string_view token) {
  std::array<uint8_t, 32> digest{};
  SHA256(reinterpret_cast<const unsigned char*>(token.data()), token.size(), digest.data());
  return digest;
}

absl::Status CheckToken(absl::string_view token, absl::string_view where) {
  if (token.size() < kMinTokenLength || token.size() > kMaxTokenLength) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": a token must have ", kMinTokenLength,
                                                   " to ", kMaxTokenLength,
                                                   " characters, this one has ", token.size()));
  }
  for (char c : token) {
    if (!InAlphabet(c)) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, ": a token may hold only A-Z a-z 0-9 - . _ ~ + / = (RFC 6750 b64token)"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<Access> AccessOf(absl::string_view role, absl::string_view where) {
  if (role == "read") return Access::kRead;
  if (role == "full") return Access::kFull;
  return absl::InvalidArgumentError(
      absl::StrCat(where, ": role '", role.substr(0, 40), "' is not read or full"));
}

}  // namespace

absl::StatusOr<TokenTable> TokenTable::Parse(absl::string_view text, absl::string_view source) {
  TokenTable table;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    line = line.substr(0, line.find('#'));
    const std::vector<absl::string_view> fields =
        absl::StrSplit(line, absl::ByAnyChar(" \t\r"), absl::SkipEmpty());
    if (fields.empty()) continue;
    const std::string where = absl::StrCat(source, ":", line_number);
    if (fields.size() != 2) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": expected 'TOKEN ROLE', found ", fields.size(), " fields"));
    }
    if (absl::Status valid = CheckToken(fields[0], where); !valid.ok()) return valid;
    absl::StatusOr<Access> access = AccessOf(fields[1], where);
    if (!access.ok()) return access.status();
    const std::array<uint8_t, 32> digest = Digest(fields[0]);
    for (const Entry& entry : table.tokens_) {
      if (entry.sha256 == digest)
        return absl::InvalidArgumentError(absl::StrCat(where, ": this token is listed twice"));
    }
    table.tokens_.push_back({digest, *access});
  }
  if (table.tokens_.empty()) return absl::InvalidArgumentError(absl::StrCat(source, ": no tokens"));
  return table;
}

absl::StatusOr<TokenTable> TokenTable::Load(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    return absl::NotFoundError(
        absl::StrCat("cannot read the auth tokens file '", file.string(), "'"));
  std::ostringstream text;
  text << in.rdbuf();
  return Parse(text.str(), file.string());
}

absl::Status TokenTable::Authorize(absl::string_view authorization, Access needed) const {
  absl::string_view credential = absl::StripAsciiWhitespace(authorization);
  if (credential.empty()) {
    return absl::UnauthenticatedError(
        "this server needs a bearer token (Authorization: Bearer TOKEN)");
  }
  if (credential.size() < 7 || !absl::EqualsIgnoreCase(credential.substr(0, 7), "bearer ")) {
    return absl::UnauthenticatedError("the credential must be 'Bearer TOKEN'");
  }
  const std::array<uint8_t, 32> digest =
      Digest(absl::StripLeadingAsciiWhitespace(credential.substr(7)));
  const Entry* match = nullptr;
  for (const Entry& entry : tokens_) {  // every entry, whichever matches
    if (CRYPTO_memcmp(entry.sha256.data(), digest.data(), digest.size()) == 0) match = &entry;
  }
  if (match == nullptr)
    return absl::UnauthenticatedError("the bearer token is not known to this server");
  if (needed == Access::kFull && match->access != Access::kFull) {
    return absl::PermissionDeniedError(
        "this token may only read (its role is 'read'); changes need a 'full' token");
  }
  return absl::OkStatus();
}

}  // namespace uavrecon::server::auth
