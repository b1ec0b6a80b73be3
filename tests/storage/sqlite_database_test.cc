#include "storage/sqlite_database.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

namespace uavrecon::storage {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A fresh folder per test (CTest runs the tests of this binary in parallel processes).
fs::path FreshDir() {
  const fs::path dir = fs::path(::testing::TempDir()) / "sqlite_database" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::unique_ptr<SqliteDatabase> OpenOrDie(const fs::path& path) {
  absl::StatusOr<std::unique_ptr<SqliteDatabase>> db = SqliteDatabase::Open(path);
  if (!db.ok()) {
    ADD_FAILURE() << db.status();
    return nullptr;
  }
  return *std::move(db);
}

// The value of a one-row query such as a PRAGMA, as text.
std::string QueryText(SqliteDatabase& db, const std::string& sql) {
  absl::StatusOr<Statement> stmt = db.Prepare(sql);
  if (!stmt.ok()) return "error: " + std::string(stmt.status().message());
  absl::StatusOr<bool> row = stmt->Step();
  if (!row.ok()) return "error: " + std::string(row.status().message());
  return *row ? stmt->ColumnText(0) : "no row";
}

TEST(SqliteDatabaseTest, OpenCreatesTheFileWithTheServicePragmas) {
  const fs::path path = FreshDir() / "store.db";
  std::unique_ptr<SqliteDatabase> db = OpenOrDie(path);
  ASSERT_NE(db, nullptr);
  EXPECT_TRUE(fs::exists(path));
  EXPECT_EQ(QueryText(*db, "PRAGMA journal_mode;"), "wal");
  EXPECT_EQ(QueryText(*db, "PRAGMA synchronous;"), "1");  // NORMAL
  EXPECT_EQ(QueryText(*db, "PRAGMA foreign_keys;"), "1");
  EXPECT_EQ(QueryText(*db, "PRAGMA busy_timeout;"), "5000");
}

TEST(SqliteDatabaseTest, OpenRefusesAFileThatIsNotADatabase) {
  const fs::path path = FreshDir() / "not-a-db";
  std::ofstream(path) << std::string(4096, 'x');
  const absl::Status status = SqliteDatabase::Open(path).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInternal);
  EXPECT_THAT(status.message(), HasSubstr(path.string()));
  EXPECT_THAT(status.message(), HasSubstr("not a database"));
}

TEST(SqliteDatabaseTest, OpenInAMissingFolderNamesThePath) {
  const fs::path path = FreshDir() / "no-such-folder" / "store.db";
  const absl::Status status = SqliteDatabase::Open(path).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInternal);
  EXPECT_THAT(status.message(), HasSubstr("cannot open database " + path.string()));
}

TEST(SqliteDatabaseTest, ErrorsNameTheStatementAndSqlitesMessage) {
  std::unique_ptr<SqliteDatabase> db = OpenOrDie(FreshDir() / "store.db");
  ASSERT_NE(db, nullptr);
  const absl::Status exec = db->Exec("CREATE TABLEX t (a INTEGER);");
  EXPECT_EQ(exec.code(), absl::StatusCode::kInternal);
  EXPECT_THAT(exec.message(), HasSubstr("CREATE TABLEX t"));
  EXPECT_THAT(exec.message(), HasSubstr("syntax error"));

  const absl::Status prepare = db->Prepare("SELECT a FROM missing_table;").status();
  EXPECT_EQ(prepare.code(), absl::StatusCode::kInternal);
  EXPECT_THAT(prepare.message(), HasSubstr("SELECT a FROM missing_table"));
  EXPECT_THAT(prepare.message(), HasSubstr("no such table: missing_table"));
  EXPECT_FALSE(IsConstraintError(prepare));
}

TEST(SqliteDatabaseTest, ConstraintViolationsAreRecognisedAndNameTheStatement) {
  std::unique_ptr<SqliteDatabase> db = OpenOrDie(FreshDir() / "store.db");
  ASSERT_NE(db, nullptr);
  ASSERT_TRUE(db->Exec("CREATE TABLE parent (id INTEGER PRIMARY KEY);"
                       "CREATE TABLE child (parent_id INTEGER NOT NULL REFERENCES parent(id));")
                  .ok());
  absl::StatusOr<Statement> insert = db->Prepare("INSERT INTO parent (id) VALUES (?);");
  ASSERT_TRUE(insert.ok()) << insert.status();
  ASSERT_TRUE(insert->Bind(1, int64_t{7}).Run().ok());
  insert->Reset();
  const absl::Status duplicate = insert->Bind(1, int64_t{7}).Run();
  EXPECT_EQ(duplicate.code(), absl::StatusCode::kInternal);
  EXPECT_TRUE(IsConstraintError(duplicate)) << duplicate;
  EXPECT_THAT(duplicate.message(), HasSubstr("INSERT INTO parent (id) VALUES (?);"));
  EXPECT_THAT(duplicate.message(), HasSubstr("UNIQUE constraint failed: parent.id"));

  // foreign_keys=ON is in force: a child without its parent is refused.
  const absl::Status orphan = db->Exec("INSERT INTO child (parent_id) VALUES (8);");
  EXPECT_TRUE(IsConstraintError(orphan)) << orphan;
  EXPECT_THAT(orphan.message(), HasSubstr("FOREIGN KEY constraint failed"));
  EXPECT_FALSE(IsConstraintError(absl::InternalError("sqlite: x: UNIQUE constraint failed")));
}

TEST(SqliteDatabaseTest, LongStatementsAreCutInMessages) {
  std::unique_ptr<SqliteDatabase> db = OpenOrDie(FreshDir() / "store.db");
  ASSERT_NE(db, nullptr);
  const std::string sql = "SELECT " + std::string(200, '1') + "x;";
  const absl::Status status = db->Prepare(sql).status();
  ASSERT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr(sql.substr(0, 60)));
  EXPECT_THAT(status.message(), ::testing::Not(HasSubstr(sql.substr(0, 61))));
}

TEST(SqliteDatabaseTest, BindsAndColumnsKeepTypesAndBytes) {
  std::unique_ptr<SqliteDatabase> db = OpenOrDie(FreshDir() / "store.db");
  ASSERT_NE(db, nullptr);
  ASSERT_TRUE(db->Exec("CREATE TABLE t (i INTEGER, d REAL, s TEXT, b BLOB, n TEXT);").ok());
  absl::StatusOr<Statement> insert = db->Prepare("INSERT INTO t VALUES (?, ?, ?, ?, ?);");
  ASSERT_TRUE(insert.ok()) << insert.status();
  const std::string blob("a\0b\xff", 4);
  ASSERT_TRUE(insert->Bind(1, int64_t{1} << 40).Bind(2, 0.25).Bind(3, absl::string_view("héllo")).BindBlob(4, blob)
                  .BindNull(5).Run().ok());
  EXPECT_EQ(db->Changes(), 1);
  EXPECT_EQ(db->LastInsertRowId(), 1);

  absl::StatusOr<Statement> select = db->Prepare("SELECT i, d, s, b, n FROM t;");
  ASSERT_TRUE(select.ok()) << select.status();
  absl::StatusOr<bool> row = select->Step();
  ASSERT_TRUE(row.ok()) << row.status();
  ASSERT_TRUE(*row);
  EXPECT_EQ(select->ColumnInt(0), int64_t{1} << 40);
  EXPECT_EQ(select->ColumnDouble(1), 0.25);
  EXPECT_EQ(select->ColumnText(2), "héllo");
  EXPECT_EQ(select->ColumnBlob(3), blob);
  EXPECT_TRUE(select->ColumnIsNull(4));
  EXPECT_FALSE(select->ColumnIsNull(0));
  EXPECT_EQ(select->ColumnText(4), "");
  row = select->Step();
  ASSERT_TRUE(row.ok());
  EXPECT_FALSE(*row);
}

TEST(SqliteDatabaseTest, ResetClearsTheBindingsForTheNextRun) {
  std::unique_ptr<SqliteDatabase> db = OpenOrDie(FreshDir() / "store.db");
  ASSERT_NE(db, nullptr);
  ASSERT_TRUE(db->Exec("CREATE TABLE t (a INTEGER, b INTEGER);").ok());
  absl::StatusOr<Statement> insert = db->Prepare("INSERT INTO t VALUES (?, ?);");
  ASSERT_TRUE(insert.ok());
  ASSERT_TRUE(insert->Bind(1, int64_t{1}).Bind(2, int64_t{2}).Run().ok());
  insert->Reset();
  ASSERT_TRUE(insert->Bind(1, int64_t{3}).Run().ok());  // b unbound after Reset: NULL
  EXPECT_EQ(db->LastInsertRowId(), 2);
  EXPECT_EQ(QueryText(*db, "SELECT count(*) FROM t WHERE b IS NULL;"), "1");
  EXPECT_EQ(QueryText(*db, "SELECT group_concat(a) FROM t;"), "1,3");

  ASSERT_TRUE(db->Exec("UPDATE t SET b = 0;").ok());
  EXPECT_EQ(db->Changes(), 2);
}

TEST(SqliteDatabaseTest, RollbackDiscardsAndIsHarmlessOutsideATransaction) {
  std::unique_ptr<SqliteDatabase> db = OpenOrDie(FreshDir() / "store.db");
  ASSERT_NE(db, nullptr);
  ASSERT_TRUE(db->Exec("CREATE TABLE t (a INTEGER);").ok());
  ASSERT_TRUE(db->Begin().ok());
  ASSERT_TRUE(db->Exec("INSERT INTO t VALUES (1);").ok());
  db->Rollback();
  EXPECT_EQ(QueryText(*db, "SELECT count(*) FROM t;"), "0");
  db->Rollback();  // no transaction: nothing happens
  ASSERT_TRUE(db->Begin().ok());
  ASSERT_TRUE(db->Exec("INSERT INTO t VALUES (2);").ok());
  ASSERT_TRUE(db->Commit().ok());
  EXPECT_EQ(QueryText(*db, "SELECT count(*) FROM t;"), "1");
  // Commit without a transaction is an error naming the statement.
  const absl::Status commit = db->Commit();
  EXPECT_EQ(commit.code(), absl::StatusCode::kInternal);
  EXPECT_THAT(commit.message(), HasSubstr("COMMIT"));
}

TEST(SqliteDatabaseTest, BeginTakesTheWriteLockAtOnce) {
  const fs::path path = FreshDir() / "store.db";
  std::unique_ptr<SqliteDatabase> writer = OpenOrDie(path);
  std::unique_ptr<SqliteDatabase> other = OpenOrDie(path);
  ASSERT_NE(writer, nullptr);
  ASSERT_NE(other, nullptr);
  ASSERT_TRUE(writer->Exec("CREATE TABLE t (a INTEGER);").ok());
  ASSERT_TRUE(other->Exec("PRAGMA busy_timeout=0;").ok());  // fail at once instead of waiting 5 s
  ASSERT_TRUE(writer->Begin().ok());
  // IMMEDIATE: the lock is held before the first write, so a second writer is refused...
  const absl::Status second = other->Begin();
  EXPECT_EQ(second.code(), absl::StatusCode::kInternal);
  EXPECT_THAT(second.message(), HasSubstr("BEGIN IMMEDIATE"));
  EXPECT_THAT(second.message(), HasSubstr("locked"));
  // ...while readers go on (WAL).
  EXPECT_EQ(QueryText(*other, "SELECT count(*) FROM t;"), "0");
  ASSERT_TRUE(writer->Commit().ok());
  EXPECT_TRUE(other->Begin().ok());
  other->Rollback();
}

TEST(SqliteDatabaseTest, StatementsMoveWithoutDoubleFinalize) {
  std::unique_ptr<SqliteDatabase> db = OpenOrDie(FreshDir() / "store.db");
  ASSERT_NE(db, nullptr);
  absl::StatusOr<Statement> one = db->Prepare("SELECT 1;");
  absl::StatusOr<Statement> two = db->Prepare("SELECT 2;");
  ASSERT_TRUE(one.ok());
  ASSERT_TRUE(two.ok());
  Statement moved(std::move(*one));
  moved = std::move(*two);  // finalizes "SELECT 1", takes "SELECT 2"
  absl::StatusOr<bool> row = moved.Step();
  ASSERT_TRUE(row.ok());
  ASSERT_TRUE(*row);
  EXPECT_EQ(moved.ColumnInt(0), 2);
}

}  // namespace
}  // namespace uavrecon::storage
