// The database schema as numbered migrations. Migration N brings `PRAGMA user_version` from
// N-1 to N; each is applied in its own transaction together with the version bump, so a crash
// leaves the schema at a whole version.
#ifndef UAVRECON_STORAGE_MIGRATIONS_H_
#define UAVRECON_STORAGE_MIGRATIONS_H_

#include "absl/status/status.h"
#include "storage/sqlite_database.h"

namespace uavrecon::storage {

// The schema version this build writes.
int LatestSchemaVersion();

// Applies every migration above the database's user_version. FAILED_PRECONDITION when the
// database is newer than this build (written by a later version: refusing protects it).
absl::Status ApplyMigrations(SqliteDatabase& db);

}  // namespace uavrecon::storage

#endif  // UAVRECON_STORAGE_MIGRATIONS_H_
