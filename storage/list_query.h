// ListMissions' filter language and opaque page tokens (AIP-158, AIP-160 subset).
//
// Filter: terms joined by ` AND `; each term is `state=NAME` (a Mission.State name) or
// `labels.KEY=VALUE`. Empty filter matches everything.
// Page token: opaque to clients; it encodes the last row returned and a digest of the filter,
// so a token reused with another filter is refused instead of silently skipping missions.
#ifndef UAVRECON_STORAGE_LIST_QUERY_H_
#define UAVRECON_STORAGE_LIST_QUERY_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include "absl/strings/string_view.h"

#include "absl/status/statusor.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::storage {

struct MissionFilter {
  std::optional<uavrecon::v1::Mission::State> state;
  std::map<std::string, std::string> labels;  // all must match
};

// INVALID_ARGUMENT naming the term that is not understood.
absl::StatusOr<MissionFilter> ParseMissionFilter(absl::string_view filter);

// Token for "continue after the mission stored at `last_row_id`" under `filter`.
std::string EncodePageToken(int64_t last_row_id, absl::string_view filter);
// The last row id; INVALID_ARGUMENT for a token that is malformed or was issued for another
// filter.
absl::StatusOr<int64_t> DecodePageToken(absl::string_view token, absl::string_view filter);

}  // namespace uavrecon::storage

#endif  // UAVRECON_STORAGE_LIST_QUERY_H_
