// A thin, safe C++ layer over one SQLite connection: pragmas for a service, prepared
// statements with typed binds, and write transactions that take the write lock up front.
//
// Not thread-safe: one SqliteDatabase (and its statements) must be used by one thread at a
// time; the repository serialises access with its own mutex.
//
// sqlite3.h stays out of this header (only the .cc includes it), so code that uses the store
// does not compile against SQLite or see its macros.
#ifndef UAVRECON_STORAGE_SQLITE_DATABASE_H_
#define UAVRECON_STORAGE_SQLITE_DATABASE_H_

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

// SQLite's handle types, as sqlite3.h declares them.
struct sqlite3;
struct sqlite3_stmt;

namespace uavrecon::storage {

class Statement;

class SqliteDatabase {
 public:
  // Opens (creating if absent) the database file and sets the service pragmas:
  // journal_mode=WAL, synchronous=NORMAL, busy_timeout=5000 ms, foreign_keys=ON.
  // INTERNAL with SQLite's message when the file cannot be opened or is not a database.
  static absl::StatusOr<std::unique_ptr<SqliteDatabase>> Open(const std::filesystem::path& path);
  ~SqliteDatabase();
  SqliteDatabase(const SqliteDatabase&) = delete;
  SqliteDatabase& operator=(const SqliteDatabase&) = delete;

  // Runs one or more statements without results. On error INTERNAL naming the SQL (its first
  // 60 characters) with SQLite's message.
  absl::Status Exec(absl::string_view sql);
  // Compiles one statement. On error INTERNAL naming the SQL (its first 60 characters) with
  // SQLite's message.
  absl::StatusOr<Statement> Prepare(absl::string_view sql);

  // `BEGIN IMMEDIATE` (takes the write lock now, so the busy handler applies), `COMMIT`,
  // `ROLLBACK`. Rollback does nothing outside a transaction.
  absl::Status Begin();
  absl::Status Commit();
  void Rollback();

  int64_t LastInsertRowId() const;
  // Rows changed by the last INSERT, UPDATE or DELETE.
  int Changes() const;

 private:
  explicit SqliteDatabase(sqlite3* db) : db_(db) {}
  sqlite3* db_;
};

// A prepared statement. Binds are 1-based like SQLite's. Step() returns true while rows come.
class Statement {
 public:
  Statement(Statement&& other) noexcept : stmt_(other.stmt_) { other.stmt_ = nullptr; }
  Statement& operator=(Statement&& other) noexcept;
  ~Statement();

  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, double value);
  Statement& Bind(int index, absl::string_view text);
  Statement& BindBlob(int index, absl::string_view bytes);
  Statement& BindNull(int index);

  // True when a row is available, false when done; INTERNAL (with the statement's SQL, its
  // first 60 characters, and SQLite's message) on error, including constraint violations (see
  // IsConstraintError).
  absl::StatusOr<bool> Step();
  // Step() expecting no row.
  absl::Status Run();
  // Makes the statement ready to run again, with every parameter unbound (NULL).
  void Reset();

  int64_t ColumnInt(int column) const;
  double ColumnDouble(int column) const;
  std::string ColumnText(int column) const;  // "" for NULL
  std::string ColumnBlob(int column) const;
  bool ColumnIsNull(int column) const;

 private:
  friend class SqliteDatabase;
  explicit Statement(sqlite3_stmt* stmt) : stmt_(stmt) {}
  sqlite3_stmt* stmt_;
};

// True when `status` came from a UNIQUE / PRIMARY KEY / FOREIGN KEY violation.
bool IsConstraintError(const absl::Status& status);

}  // namespace uavrecon::storage

#endif  // UAVRECON_STORAGE_SQLITE_DATABASE_H_
