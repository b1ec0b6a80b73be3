// The service's store: missions, their event history and their artifacts, in one data folder:
//
//   DATA_DIR/uavrecon.db                 SQLite (schema: storage/migrations.cc)
//   DATA_DIR/artifacts/<mission_id>/...  result files, written durably, indexed with SHA-256
//   DATA_DIR/uploads/<mission_id>/...    files uploaded with a mission's spec
//
// Thread-safe: every method may be called from any thread (one connection behind a mutex;
// each write is one `BEGIN IMMEDIATE` transaction, so a crash leaves whole operations only).
// Unknown mission ids are NOT_FOUND; storage failures are INTERNAL with the cause.
#ifndef UAVRECON_STORAGE_MISSION_REPOSITORY_H_
#define UAVRECON_STORAGE_MISSION_REPOSITORY_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include "absl/strings/string_view.h"
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "storage/sqlite_database.h"
#include "uavrecon/v1/mission.pb.h"
#include "uavrecon/v1/service.pb.h"

namespace uavrecon::storage {

struct ArtifactRecord {
  uavrecon::v1::ArtifactKind kind = uavrecon::v1::ARTIFACT_KIND_UNSPECIFIED;
  std::filesystem::path path;  // absolute
  int64_t size_bytes = 0;
  std::string sha256;  // lower-case hex
};

// An artifact to store with a mission's end: its bytes are written to a file.
struct ArtifactContent {
  uavrecon::v1::ArtifactKind kind = uavrecon::v1::ARTIFACT_KIND_UNSPECIFIED;
  std::string bytes;
};

struct MissionPage {
  std::vector<uavrecon::v1::Mission> missions;  // newest first
  std::string next_page_token;                  // empty on the last page
};

struct CreateOutcome {
  uavrecon::v1::Mission mission;
  bool created = true;  // false when `request_id` matched an earlier create (AIP-155)
};

// `mission_id` rules: 1-63 characters of [a-z0-9-], starting with a letter or digit.
// INVALID_ARGUMENT naming the value otherwise.
absl::Status ValidateMissionId(absl::string_view mission_id);

class MissionRepository {
 public:
  // Opens or creates the store in `data_dir` (created if absent), applies migrations, and
  // removes leftovers of interrupted writes (`*.tmp` files, artifact and upload folders of
  // missions the database does not know).
  static absl::StatusOr<std::unique_ptr<MissionRepository>> Open(const std::filesystem::path& data_dir);

  const std::filesystem::path& data_dir() const { return data_dir_; }

  // Stores a new PENDING mission with `mission.spec()` and `mission.labels()`, create_time =
  // now. Empty `mission_id` gets a generated one. A non-empty `request_id` already used
  // returns that earlier mission with created=false (nothing written). ALREADY_EXISTS for a
  // taken mission_id, INVALID_ARGUMENT for a malformed one. `uploads` (name -> bytes; names
  // are plain file names, checked by the caller) are written to the mission's upload folder.
  absl::StatusOr<CreateOutcome> CreateMission(const uavrecon::v1::Mission& mission, std::string mission_id,
                                              absl::string_view request_id,
                                              const std::map<std::string, std::string>& uploads = {});

  absl::StatusOr<uavrecon::v1::Mission> GetMission(absl::string_view mission_id);

  // Newest first. page_size must be positive (the caller applies defaults and caps); the
  // token and filter are as in storage/list_query.h (INVALID_ARGUMENT when bad).
  absl::StatusOr<MissionPage> ListMissions(int page_size, absl::string_view page_token, absl::string_view filter);

  // PENDING -> RUNNING for a new attempt: start_time = now, attempt_count + 1, and the event
  // history and artifacts of an earlier attempt are removed (missions are deterministic, an
  // attempt starts from the beginning). FAILED_PRECONDITION unless PENDING.
  absl::StatusOr<uavrecon::v1::Mission> StartAttempt(absl::string_view mission_id);

  // Appends events (their `sequence` must be larger than every stored one). FAILED_PRECONDITION
  // for a mission that has ended.
  absl::Status AppendEvents(absl::string_view mission_id, std::span<const uavrecon::v1::MissionEvent> events);

  // Stored events with sequence > after_sequence, in order, at most `limit`.
  absl::StatusOr<std::vector<uavrecon::v1::MissionEvent>> ListEvents(absl::string_view mission_id,
                                                                     int64_t after_sequence, int limit);

  // Ends a RUNNING (or PENDING, for a cancel before start) mission in one transaction: the
  // artifact files are written first, durably; then the final state, error, summary,
  // end_time, the artifact index and the `final_events` are recorded together, so a crash
  // leaves either the running mission (re-run on restart) or the whole result.
  // FAILED_PRECONDITION if it has already ended.
  absl::StatusOr<uavrecon::v1::Mission> FinishMission(absl::string_view mission_id, uavrecon::v1::Mission::State state,
                                                      absl::string_view error,
                                                      const uavrecon::v1::MissionSummary* summary,
                                                      std::span<const ArtifactContent> artifacts,
                                                      std::span<const uavrecon::v1::MissionEvent> final_events);

  // NOT_FOUND when the mission or that artifact does not exist.
  absl::StatusOr<ArtifactRecord> GetArtifact(absl::string_view mission_id, uavrecon::v1::ArtifactKind kind);

  // The folder where the mission's uploaded files are (may not exist).
  std::filesystem::path UploadDirectory(absl::string_view mission_id) const;

  // Removes an ended mission, its events and files. FAILED_PRECONDITION while PENDING or RUNNING.
  absl::Status DeleteMission(absl::string_view mission_id);

  // After a restart: missions left RUNNING go back to PENDING. Returns every PENDING mission
  // id, oldest first, for the caller to queue again.
  absl::StatusOr<std::vector<std::string>> RecoverUnfinishedMissions();

  // Test-only fault injection: called with the name of each crash point as it is passed
  // ("finish:files_written" after the artifact files and before the transaction that indexes
  // them, "finish:committed" after it). A hook that kills the process simulates a crash there.
  void set_crash_point_hook(std::function<void(absl::string_view point)> hook) { crash_point_hook_ = std::move(hook); }

  // `PRAGMA integrity_check`: OK when the database reports "ok", DATA_LOSS with its report.
  absl::Status CheckIntegrity();

 private:
  MissionRepository(std::filesystem::path data_dir, std::unique_ptr<SqliteDatabase> db)
      : data_dir_(std::move(data_dir)), db_(std::move(db)) {}
  absl::Status RemoveLeftovers();
  absl::StatusOr<int64_t> RowIdLocked(absl::string_view mission_id);
  absl::StatusOr<uavrecon::v1::Mission> ReadMissionLocked(int64_t row_id);
  absl::StatusOr<uavrecon::v1::Mission> GetMissionLockedById(absl::string_view mission_id);
  std::filesystem::path ArtifactDirectory(absl::string_view mission_id) const;

  const std::filesystem::path data_dir_;
  std::mutex mutex_;
  std::unique_ptr<SqliteDatabase> db_;
  std::function<void(absl::string_view)> crash_point_hook_;
};

}  // namespace uavrecon::storage

#endif  // UAVRECON_STORAGE_MISSION_REPOSITORY_H_
