#include "storage/migrations.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "storage/sqlite_database.h"

namespace uavrecon::storage {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

class MigrationsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path dir = fs::path(::testing::TempDir()) / "migrations" /
                         ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir);
    fs::create_directories(dir);
    path_ = dir / "store.db";
    Reopen();
  }
  void Reopen() {
    db_.reset();
    absl::StatusOr<std::unique_ptr<SqliteDatabase>> db = SqliteDatabase::Open(path_);
    ASSERT_TRUE(db.ok()) << db.status();
    db_ = *std::move(db);
  }
  int64_t QueryInt(const std::string& sql) {
    absl::StatusOr<Statement> stmt = db_->Prepare(sql);
    EXPECT_TRUE(stmt.ok()) << stmt.status();
    if (!stmt.ok()) return -1;
    absl::StatusOr<bool> row = stmt->Step();
    EXPECT_TRUE(row.ok() && *row) << sql;
    return row.ok() && *row ? stmt->ColumnInt(0) : -1;
  }
  int64_t UserVersion() { return QueryInt("PRAGMA user_version;"); }
  int64_t Tables() { return QueryInt("SELECT count(*) FROM sqlite_master WHERE type = 'table';"); }

  fs::path path_;
  std::unique_ptr<SqliteDatabase> db_;
};

TEST_F(MigrationsTest, AFreshDatabaseReachesTheLatestVersionWithTheSchema) {
  ASSERT_GE(LatestSchemaVersion(), 1);
  EXPECT_EQ(UserVersion(), 0);
  ASSERT_TRUE(ApplyMigrations(*db_).ok());
  EXPECT_EQ(UserVersion(), LatestSchemaVersion());
  for (const char* table : {"missions", "mission_labels", "mission_events", "artifacts"}) {
    EXPECT_EQ(QueryInt(absl::StrCat("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = '", table, "';")),
              1)
        << table;
  }
}

TEST_F(MigrationsTest, ApplyingTwiceIsANoOpAndKeepsTheData) {
  ASSERT_TRUE(ApplyMigrations(*db_).ok());
  ASSERT_TRUE(db_->Exec("INSERT INTO missions (mission_id, state, spec, create_time_us) VALUES ('a', 1, x'', 0);").ok());
  const int64_t tables = Tables();
  ASSERT_TRUE(ApplyMigrations(*db_).ok());
  Reopen();
  ASSERT_TRUE(ApplyMigrations(*db_).ok());  // as at every server start
  EXPECT_EQ(UserVersion(), LatestSchemaVersion());
  EXPECT_EQ(Tables(), tables);
  EXPECT_EQ(QueryInt("SELECT count(*) FROM missions;"), 1);
}

TEST_F(MigrationsTest, ADatabaseFromANewerBuildIsRefusedAndLeftAlone) {
  const int newer = LatestSchemaVersion() + 1;
  ASSERT_TRUE(db_->Exec(absl::StrCat("PRAGMA user_version=", newer, ";")).ok());
  const absl::Status status = ApplyMigrations(*db_);
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr(absl::StrCat("database schema version ", newer, " is newer than this build's ",
                                                       LatestSchemaVersion())));
  EXPECT_EQ(UserVersion(), newer);
  EXPECT_EQ(Tables(), 0);
}

// Each migration commits together with its version bump: one that fails leaves the schema
// and the version as they were.
TEST_F(MigrationsTest, AFailingMigrationLeavesTheVersionAndSchemaWhole) {
  ASSERT_TRUE(db_->Exec("CREATE TABLE mission_events (x INTEGER);").ok());  // in migration 1's way
  const absl::Status status = ApplyMigrations(*db_);
  EXPECT_EQ(status.code(), absl::StatusCode::kInternal);
  EXPECT_THAT(status.message(), HasSubstr("migration 1 failed"));
  EXPECT_THAT(status.message(), HasSubstr("mission_events already exists"));
  EXPECT_EQ(UserVersion(), 0);
  EXPECT_EQ(Tables(), 1);  // migration 1 created missions and mission_labels first; rolled back
  EXPECT_TRUE(db_->Begin().ok()) << "the failed migration's transaction is still open";
  db_->Rollback();
}

}  // namespace
}  // namespace uavrecon::storage
