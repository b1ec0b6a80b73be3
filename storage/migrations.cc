#include "storage/migrations.h"

#include <array>

#include "absl/strings/str_cat.h"

namespace uavrecon::storage {
namespace {

// Never edit a released migration; append a new one.
constexpr std::array<const char*, 1> kMigrations = {
    // 1: missions, their labels, the event history, and the artifact index. Times are
    // microseconds since the Unix epoch; protos are stored serialized (binary).
    R"sql(
CREATE TABLE missions (
  row_id INTEGER PRIMARY KEY AUTOINCREMENT,
  mission_id TEXT NOT NULL UNIQUE,
  request_id TEXT UNIQUE,
  state INTEGER NOT NULL,
  spec BLOB NOT NULL,
  create_time_us INTEGER NOT NULL,
  start_time_us INTEGER,
  end_time_us INTEGER,
  error TEXT NOT NULL DEFAULT '',
  summary BLOB,
  attempt_count INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX missions_by_state ON missions(state, row_id);
CREATE TABLE mission_labels (
  mission_row INTEGER NOT NULL REFERENCES missions(row_id) ON DELETE CASCADE,
  key TEXT NOT NULL,
  value TEXT NOT NULL,
  PRIMARY KEY (mission_row, key)
);
CREATE INDEX labels_by_key_value ON mission_labels(key, value);
CREATE TABLE mission_events (
  mission_row INTEGER NOT NULL REFERENCES missions(row_id) ON DELETE CASCADE,
  sequence INTEGER NOT NULL,
  event BLOB NOT NULL,
  PRIMARY KEY (mission_row, sequence)
) WITHOUT ROWID;
CREATE TABLE artifacts (
  mission_row INTEGER NOT NULL REFERENCES missions(row_id) ON DELETE CASCADE,
  kind INTEGER NOT NULL,
  file_name TEXT NOT NULL,
  size_bytes INTEGER NOT NULL,
  sha256 TEXT NOT NULL,
  PRIMARY KEY (mission_row, kind)
) WITHOUT ROWID;
)sql",
};

absl::StatusOr<int> UserVersion(SqliteDatabase& db) {
  absl::StatusOr<Statement> stmt = db.Prepare("PRAGMA user_version;");
  if (!stmt.ok()) return stmt.status();
  absl::StatusOr<bool> row = stmt->Step();
  if (!row.ok()) return row.status();
  return *row ? static_cast<int>(stmt->ColumnInt(0)) : 0;
}

}  // namespace

int LatestSchemaVersion() { return static_cast<int>(kMigrations.size()); }

absl::Status ApplyMigrations(SqliteDatabase& db) {
  absl::StatusOr<int> version = UserVersion(db);
  if (!version.ok()) return version.status();
  if (*version > LatestSchemaVersion()) {
    return absl::FailedPreconditionError(absl::StrCat("database schema version ", *version,
                                                      " is newer than this build's ", LatestSchemaVersion(),
                                                      "; refusing to open it"));
  }
  for (int next = *version + 1; next <= LatestSchemaVersion(); ++next) {
    if (absl::Status s = db.Begin(); !s.ok()) return s;
    absl::Status s = db.Exec(kMigrations[static_cast<size_t>(next - 1)]);
    if (s.ok()) s = db.Exec(absl::StrCat("PRAGMA user_version=", next, ";"));
    if (s.ok()) s = db.Commit();
    if (!s.ok()) {
      db.Rollback();
      return absl::InternalError(absl::StrCat("migration ", next, " failed: ", s.message()));
    }
  }
  return absl::OkStatus();
}

}  // namespace uavrecon::storage
