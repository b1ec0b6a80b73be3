#include "storage/list_query.h"

#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/escaping.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace uavrecon::storage {
namespace v1 = ::uavrecon::v1;
namespace {

// FNV-1a, 64 bit: a digest of the filter text to bind a token to its filter (not security).
uint64_t Fnv1a(absl::string_view text) {
  uint64_t hash = 1469598103934665603ULL;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ULL;
  }
  return hash;
}

}  // namespace

absl::StatusOr<MissionFilter> ParseMissionFilter(absl::string_view filter) {
  MissionFilter parsed;
  if (absl::StripAsciiWhitespace(filter).empty()) return parsed;
  for (absl::string_view raw_term : absl::StrSplit(filter, " AND ")) {
    const absl::string_view term = absl::StripAsciiWhitespace(raw_term);
    const size_t equals = term.find('=');
    if (equals == absl::string_view::npos || equals == 0 || equals + 1 == term.size()) {
      return absl::InvalidArgumentError(
          absl::StrCat("filter: term '", term, "' is not KEY=VALUE (use state=NAME or labels.KEY=VALUE)"));
    }
    absl::string_view key = absl::StripAsciiWhitespace(term.substr(0, equals));
    const absl::string_view value = absl::StripAsciiWhitespace(term.substr(equals + 1));
    if (key == "state") {
      v1::Mission::State state;
      if (!v1::Mission::State_Parse(std::string(value), &state) || state == v1::Mission::STATE_UNSPECIFIED) {
        return absl::InvalidArgumentError(absl::StrCat(
            "filter: state '", value, "' is not one of PENDING, RUNNING, SUCCEEDED, FAILED, CANCELLED"));
      }
      parsed.state = state;
    } else if (absl::ConsumePrefix(&key, "labels.") && !key.empty()) {
      parsed.labels[std::string(key)] = std::string(value);
    } else {
      return absl::InvalidArgumentError(
          absl::StrCat("filter: unknown field '", term.substr(0, equals), "' (use state or labels.KEY)"));
    }
  }
  return parsed;
}

std::string EncodePageToken(int64_t last_row_id, absl::string_view filter) {
  return absl::WebSafeBase64Escape(absl::StrCat("v1:", last_row_id, ":", Fnv1a(filter)));
}

absl::StatusOr<int64_t> DecodePageToken(absl::string_view token, absl::string_view filter) {
  std::string plain;
  const auto invalid = absl::InvalidArgumentError(
      absl::StrCat("page_token '", token.substr(0, 40), "' is not a token this server issued"));
  if (!absl::WebSafeBase64Unescape(token, &plain)) return invalid;
  const std::vector<absl::string_view> parts = absl::StrSplit(plain, ':');
  int64_t row_id = 0;
  uint64_t digest = 0;
  if (parts.size() != 3 || parts[0] != "v1" || !absl::SimpleAtoi(parts[1], &row_id) ||
      !absl::SimpleAtoi(parts[2], &digest) || row_id <= 0) {
    return invalid;
  }
  if (digest != Fnv1a(filter)) {
    return absl::InvalidArgumentError("page_token was issued for a different filter; start again without it");
  }
  return row_id;
}

}  // namespace uavrecon::storage
