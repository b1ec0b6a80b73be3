#include "storage/mission_repository.h"

#include <random>
#include <system_error>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "proto/artifact_kinds.h"
#include "storage/artifact_files.h"
#include "storage/list_query.h"
#include "storage/migrations.h"

namespace uavrecon::storage {
namespace fs = std::filesystem;
namespace v1 = ::uavrecon::v1;
namespace {

constexpr const char* kMissionColumns =
    "row_id, mission_id, state, spec, create_time_us, start_time_us, end_time_us, error, summary, attempt_count";

bool HasEnded(v1::Mission::State state) {
  return state == v1::Mission::SUCCEEDED || state == v1::Mission::FAILED || state == v1::Mission::CANCELLED;
}

void SetTimestamp(int64_t unix_micros, google::protobuf::Timestamp* timestamp) {
  timestamp->set_seconds(unix_micros / 1000000);
  timestamp->set_nanos(static_cast<int32_t>((unix_micros % 1000000) * 1000));
}

int64_t NowMicros() { return absl::ToUnixMicros(absl::Now()); }

std::string GenerateMissionId() {
  // Time-ordered prefix for humans, random suffix against collisions.
  static thread_local std::mt19937_64 random(std::random_device{}());
  return absl::StrFormat("m%x-%06x", absl::ToUnixSeconds(absl::Now()), random() & 0xffffff);
}

void RemoveQuietly(const fs::path& path) {
  std::error_code ignored;
  fs::remove_all(path, ignored);
}

// Runs `body` inside BEGIN IMMEDIATE ... COMMIT; rolls back when it or the commit fails.
template <typename Body>
absl::Status InTransaction(SqliteDatabase& db, Body&& body) {
  if (absl::Status s = db.Begin(); !s.ok()) return s;
  absl::Status status = body();
  if (status.ok()) status = db.Commit();
  if (!status.ok()) db.Rollback();
  return status;
}

}  // namespace

absl::Status ValidateMissionId(absl::string_view mission_id) {
  const bool length_ok = !mission_id.empty() && mission_id.size() <= 63;
  bool characters_ok = length_ok && mission_id.front() != '-';
  for (char c : mission_id) characters_ok = characters_ok && (absl::ascii_islower(c) || absl::ascii_isdigit(c) || c == '-');
  if (!characters_ok) {
    return absl::InvalidArgumentError(absl::StrCat("mission_id '", mission_id.substr(0, 80),
                                                   "' must be 1-63 characters of a-z, 0-9 and '-', not starting with '-'"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<MissionRepository>> MissionRepository::Open(const fs::path& data_dir) {
  std::error_code error;
  fs::create_directories(data_dir / "artifacts", error);
  if (!error) fs::create_directories(data_dir / "uploads", error);
  if (error) return absl::InternalError(absl::StrCat("cannot create data dir ", data_dir.string(), ": ", error.message()));
  const fs::path absolute = fs::absolute(data_dir);
  absl::StatusOr<std::unique_ptr<SqliteDatabase>> db = SqliteDatabase::Open(absolute / "uavrecon.db");
  if (!db.ok()) return db.status();
  if (absl::Status s = ApplyMigrations(**db); !s.ok()) return s;
  std::unique_ptr<MissionRepository> repository(new MissionRepository(absolute, std::move(*db)));
  if (absl::Status s = repository->RemoveLeftovers(); !s.ok()) return s;
  return repository;
}

fs::path MissionRepository::ArtifactDirectory(absl::string_view mission_id) const {
  return data_dir_ / "artifacts" / std::string(mission_id);
}

fs::path MissionRepository::UploadDirectory(absl::string_view mission_id) const {
  return data_dir_ / "uploads" / std::string(mission_id);
}

absl::Status MissionRepository::RemoveLeftovers() {
  std::lock_guard lock(mutex_);
  for (const char* area : {"artifacts", "uploads"}) {
    std::error_code error;
    for (const fs::directory_entry& entry : fs::directory_iterator(data_dir_ / area, error)) {
      const std::string id = entry.path().filename().string();
      if (!entry.is_directory()) {
        RemoveQuietly(entry.path());
        continue;
      }
      // Only a folder the database does not know goes: a lookup that fails for another
      // reason (a locked or damaged database) must not delete real results.
      if (absl::StatusOr<int64_t> row = RowIdLocked(id); !row.ok()) {
        if (row.status().code() != absl::StatusCode::kNotFound) return row.status();
        RemoveQuietly(entry.path());
        continue;
      }
      std::error_code inner_error;
      for (const fs::directory_entry& file : fs::directory_iterator(entry.path(), inner_error)) {
        if (file.path().extension() == ".tmp") RemoveQuietly(file.path());
      }
    }
    if (error) return absl::InternalError(absl::StrCat("cannot list ", (data_dir_ / area).string(), ": ", error.message()));
  }
  return absl::OkStatus();
}

absl::StatusOr<int64_t> MissionRepository::RowIdLocked(absl::string_view mission_id) {
  absl::StatusOr<Statement> stmt = db_->Prepare("SELECT row_id FROM missions WHERE mission_id = ?;");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, mission_id);
  absl::StatusOr<bool> row = stmt->Step();
  if (!row.ok()) return row.status();
  if (!*row) return absl::NotFoundError(absl::StrCat("mission '", mission_id, "' does not exist"));
  return stmt->ColumnInt(0);
}

absl::StatusOr<v1::Mission> MissionRepository::ReadMissionLocked(int64_t row_id) {
  absl::StatusOr<Statement> stmt = db_->Prepare(absl::StrCat("SELECT ", kMissionColumns, " FROM missions WHERE row_id = ?;"));
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, row_id);
  absl::StatusOr<bool> row = stmt->Step();
  if (!row.ok()) return row.status();
  if (!*row) return absl::NotFoundError(absl::StrCat("mission row ", row_id, " does not exist"));
  v1::Mission mission;
  mission.set_name(absl::StrCat("missions/", stmt->ColumnText(1)));
  mission.set_state(static_cast<v1::Mission::State>(stmt->ColumnInt(2)));
  if (!mission.mutable_spec()->ParseFromString(stmt->ColumnBlob(3))) {
    return absl::DataLossError(absl::StrCat("stored spec of ", mission.name(), " does not parse"));
  }
  SetTimestamp(stmt->ColumnInt(4), mission.mutable_create_time());
  if (!stmt->ColumnIsNull(5)) SetTimestamp(stmt->ColumnInt(5), mission.mutable_start_time());
  if (!stmt->ColumnIsNull(6)) SetTimestamp(stmt->ColumnInt(6), mission.mutable_end_time());
  mission.set_error(stmt->ColumnText(7));
  if (!stmt->ColumnIsNull(8) && !mission.mutable_summary()->ParseFromString(stmt->ColumnBlob(8))) {
    return absl::DataLossError(absl::StrCat("stored summary of ", mission.name(), " does not parse"));
  }
  mission.set_attempt_count(static_cast<int32_t>(stmt->ColumnInt(9)));

  absl::StatusOr<Statement> labels = db_->Prepare("SELECT key, value FROM mission_labels WHERE mission_row = ?;");
  if (!labels.ok()) return labels.status();
  labels->Bind(1, row_id);
  for (;;) {
    absl::StatusOr<bool> label_row = labels->Step();
    if (!label_row.ok()) return label_row.status();
    if (!*label_row) break;
    (*mission.mutable_labels())[labels->ColumnText(0)] = labels->ColumnText(1);
  }
  return mission;
}

absl::StatusOr<CreateOutcome> MissionRepository::CreateMission(const v1::Mission& mission, std::string mission_id,
                                                               absl::string_view request_id,
                                                               const std::map<std::string, std::string>& uploads) {
  std::lock_guard lock(mutex_);
  if (!request_id.empty()) {
    absl::StatusOr<Statement> stmt = db_->Prepare("SELECT row_id FROM missions WHERE request_id = ?;");
    if (!stmt.ok()) return stmt.status();
    stmt->Bind(1, request_id);
    absl::StatusOr<bool> row = stmt->Step();
    if (!row.ok()) return row.status();
    if (*row) {
      absl::StatusOr<v1::Mission> earlier = ReadMissionLocked(stmt->ColumnInt(0));
      if (!earlier.ok()) return earlier.status();
      return CreateOutcome{*std::move(earlier), false};
    }
  }
  if (mission_id.empty()) {
    do mission_id = GenerateMissionId();
    while (RowIdLocked(mission_id).ok());
  } else {
    if (absl::Status s = ValidateMissionId(mission_id); !s.ok()) return s;
    if (RowIdLocked(mission_id).ok()) {
      return absl::AlreadyExistsError(absl::StrCat("mission '", mission_id, "' already exists"));
    }
  }
  const fs::path upload_dir = UploadDirectory(mission_id);
  RemoveQuietly(upload_dir);  // a leftover of an interrupted create with this id
  int64_t row_id = 0;
  absl::Status status = InTransaction(*db_, [&]() -> absl::Status {
    absl::StatusOr<Statement> insert = db_->Prepare(
        "INSERT INTO missions (mission_id, request_id, state, spec, create_time_us) VALUES (?, ?, ?, ?, ?);");
    if (!insert.ok()) return insert.status();
    insert->Bind(1, mission_id);
    if (request_id.empty()) insert->BindNull(2); else insert->Bind(2, request_id);
    insert->Bind(3, static_cast<int64_t>(v1::Mission::PENDING))
        .BindBlob(4, mission.spec().SerializeAsString())
        .Bind(5, NowMicros());
    if (absl::Status s = insert->Run(); !s.ok()) return s;
    row_id = db_->LastInsertRowId();
    absl::StatusOr<Statement> label = db_->Prepare("INSERT INTO mission_labels (mission_row, key, value) VALUES (?, ?, ?);");
    if (!label.ok()) return label.status();
    for (const auto& [key, value] : mission.labels()) {
      label->Reset();
      label->Bind(1, row_id).Bind(2, key).Bind(3, value);
      if (absl::Status s = label->Run(); !s.ok()) return s;
    }
    if (!uploads.empty()) {
      std::error_code error;
      fs::create_directories(upload_dir, error);
      if (error) return absl::InternalError(absl::StrCat("cannot create ", upload_dir.string(), ": ", error.message()));
      for (const auto& [name, bytes] : uploads) {
        if (absl::Status s = WriteFileDurably(upload_dir / name, bytes); !s.ok()) return s;
      }
    }
    return absl::OkStatus();
  });
  if (!status.ok()) {
    RemoveQuietly(upload_dir);
    return status;
  }
  absl::StatusOr<v1::Mission> stored = ReadMissionLocked(row_id);
  if (!stored.ok()) return stored.status();
  return CreateOutcome{*std::move(stored), true};
}

absl::StatusOr<v1::Mission> MissionRepository::GetMissionLockedById(absl::string_view mission_id) {
  absl::StatusOr<int64_t> row_id = RowIdLocked(mission_id);
  if (!row_id.ok()) return row_id.status();
  return ReadMissionLocked(*row_id);
}

absl::StatusOr<v1::Mission> MissionRepository::GetMission(absl::string_view mission_id) {
  std::lock_guard lock(mutex_);
  return GetMissionLockedById(mission_id);
}

absl::StatusOr<MissionPage> MissionRepository::ListMissions(int page_size, absl::string_view page_token,
                                                            absl::string_view filter) {
  if (page_size <= 0) return absl::InvalidArgumentError(absl::StrCat("page_size ", page_size, " must be positive"));
  absl::StatusOr<MissionFilter> parsed = ParseMissionFilter(filter);
  if (!parsed.ok()) return parsed.status();
  int64_t before_row = INT64_MAX;
  if (!page_token.empty()) {
    absl::StatusOr<int64_t> last = DecodePageToken(page_token, filter);
    if (!last.ok()) return last.status();
    before_row = *last;
  }
  std::string sql = "SELECT m.row_id FROM missions m WHERE m.row_id < ?";
  if (parsed->state.has_value()) absl::StrAppend(&sql, " AND m.state = ?");
  for (size_t i = 0; i < parsed->labels.size(); ++i) {
    absl::StrAppend(&sql, " AND EXISTS (SELECT 1 FROM mission_labels l WHERE l.mission_row = m.row_id"
                          " AND l.key = ? AND l.value = ?)");
  }
  absl::StrAppend(&sql, " ORDER BY m.row_id DESC LIMIT ?;");

  std::lock_guard lock(mutex_);
  absl::StatusOr<Statement> stmt = db_->Prepare(sql);
  if (!stmt.ok()) return stmt.status();
  int index = 1;
  stmt->Bind(index++, before_row);
  if (parsed->state.has_value()) stmt->Bind(index++, static_cast<int64_t>(*parsed->state));
  for (const auto& [key, value] : parsed->labels) {
    stmt->Bind(index, key).Bind(index + 1, value);
    index += 2;
  }
  stmt->Bind(index++, static_cast<int64_t>(page_size) + 1);
  std::vector<int64_t> rows;
  for (;;) {
    absl::StatusOr<bool> row = stmt->Step();
    if (!row.ok()) return row.status();
    if (!*row) break;
    rows.push_back(stmt->ColumnInt(0));
  }
  MissionPage page;
  const bool more = rows.size() > static_cast<size_t>(page_size);
  if (more) rows.resize(static_cast<size_t>(page_size));
  for (int64_t row_id : rows) {
    absl::StatusOr<v1::Mission> mission = ReadMissionLocked(row_id);
    if (!mission.ok()) return mission.status();
    page.missions.push_back(*std::move(mission));
  }
  if (more) page.next_page_token = EncodePageToken(rows.back(), filter);
  return page;
}

absl::StatusOr<v1::Mission> MissionRepository::StartAttempt(absl::string_view mission_id) {
  std::lock_guard lock(mutex_);
  absl::StatusOr<int64_t> row_id = RowIdLocked(mission_id);
  if (!row_id.ok()) return row_id.status();
  absl::Status status = InTransaction(*db_, [&]() -> absl::Status {
    absl::StatusOr<Statement> update = db_->Prepare(
        "UPDATE missions SET state = ?, start_time_us = ?, end_time_us = NULL, error = '', summary = NULL,"
        " attempt_count = attempt_count + 1 WHERE row_id = ? AND state = ?;");
    if (!update.ok()) return update.status();
    update->Bind(1, static_cast<int64_t>(v1::Mission::RUNNING)).Bind(2, NowMicros()).Bind(3, *row_id)
        .Bind(4, static_cast<int64_t>(v1::Mission::PENDING));
    if (absl::Status s = update->Run(); !s.ok()) return s;
    if (db_->Changes() != 1) {
      return absl::FailedPreconditionError(absl::StrCat("mission '", mission_id, "' is not PENDING"));
    }
    for (const char* table : {"mission_events", "artifacts"}) {
      absl::StatusOr<Statement> clear = db_->Prepare(absl::StrCat("DELETE FROM ", table, " WHERE mission_row = ?;"));
      if (!clear.ok()) return clear.status();
      clear->Bind(1, *row_id);
      if (absl::Status s = clear->Run(); !s.ok()) return s;
    }
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  RemoveQuietly(ArtifactDirectory(mission_id));
  return ReadMissionLocked(*row_id);
}

namespace {

absl::Status InsertEvents(SqliteDatabase& db, int64_t row_id, std::span<const v1::MissionEvent> events) {
  absl::StatusOr<Statement> insert = db.Prepare("INSERT INTO mission_events (mission_row, sequence, event) VALUES (?, ?, ?);");
  if (!insert.ok()) return insert.status();
  for (const v1::MissionEvent& event : events) {
    insert->Reset();
    insert->Bind(1, row_id).Bind(2, event.sequence()).BindBlob(3, event.SerializeAsString());
    if (absl::Status s = insert->Run(); !s.ok()) {
      if (IsConstraintError(s)) {
        return absl::InvalidArgumentError(absl::StrCat("event sequence ", event.sequence(), " is already stored"));
      }
      return s;
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status MissionRepository::AppendEvents(absl::string_view mission_id, std::span<const v1::MissionEvent> events) {
  std::lock_guard lock(mutex_);
  // Called for every event of a running mission: read only the row id and state (not the
  // stored spec and labels).
  absl::StatusOr<Statement> lookup = db_->Prepare("SELECT row_id, state FROM missions WHERE mission_id = ?;");
  if (!lookup.ok()) return lookup.status();
  lookup->Bind(1, mission_id);
  absl::StatusOr<bool> row = lookup->Step();
  if (!row.ok()) return row.status();
  if (!*row) return absl::NotFoundError(absl::StrCat("mission '", mission_id, "' does not exist"));
  const int64_t row_id = lookup->ColumnInt(0);
  if (HasEnded(static_cast<v1::Mission::State>(lookup->ColumnInt(1)))) {
    return absl::FailedPreconditionError(absl::StrCat("mission '", mission_id, "' has ended"));
  }
  return InTransaction(*db_, [&] { return InsertEvents(*db_, row_id, events); });
}

absl::StatusOr<std::vector<v1::MissionEvent>> MissionRepository::ListEvents(absl::string_view mission_id,
                                                                           int64_t after_sequence, int limit) {
  std::lock_guard lock(mutex_);
  absl::StatusOr<int64_t> row_id = RowIdLocked(mission_id);
  if (!row_id.ok()) return row_id.status();
  absl::StatusOr<Statement> stmt = db_->Prepare(
      "SELECT event FROM mission_events WHERE mission_row = ? AND sequence > ? ORDER BY sequence LIMIT ?;");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, *row_id).Bind(2, after_sequence).Bind(3, static_cast<int64_t>(limit));
  std::vector<v1::MissionEvent> events;
  for (;;) {
    absl::StatusOr<bool> row = stmt->Step();
    if (!row.ok()) return row.status();
    if (!*row) break;
    if (!events.emplace_back().ParseFromString(stmt->ColumnBlob(0))) {
      return absl::DataLossError(absl::StrCat("a stored event of mission '", mission_id, "' does not parse"));
    }
  }
  return events;
}

absl::StatusOr<v1::Mission> MissionRepository::FinishMission(absl::string_view mission_id, v1::Mission::State state,
                                                             absl::string_view error, const v1::MissionSummary* summary,
                                                             std::span<const ArtifactContent> artifacts,
                                                             std::span<const v1::MissionEvent> final_events) {
  if (!HasEnded(state)) return absl::InvalidArgumentError("FinishMission needs SUCCEEDED, FAILED or CANCELLED");
  {
    std::lock_guard lock(mutex_);
    absl::StatusOr<v1::Mission> current = GetMissionLockedById(mission_id);
    if (!current.ok()) return current.status();
    if (HasEnded(current->state())) {
      return absl::FailedPreconditionError(absl::StrCat("mission '", mission_id, "' has already ended"));
    }
  }
  // Files first and outside the lock (fsyncs take milliseconds); the index below makes them
  // visible. A crash here leaves files the next Open or attempt removes.
  const fs::path dir = ArtifactDirectory(mission_id);
  std::vector<ArtifactRecord> records;
  if (!artifacts.empty()) {
    std::error_code fs_error;
    fs::create_directories(dir, fs_error);
    if (fs_error) return absl::InternalError(absl::StrCat("cannot create ", dir.string(), ": ", fs_error.message()));
    if (absl::Status s = SyncDirectory(dir.parent_path()); !s.ok()) return s;
  }
  for (const ArtifactContent& artifact : artifacts) {
    const std::string file_name = proto::ArtifactFileName(artifact.kind);
    if (file_name.empty()) return absl::InvalidArgumentError(absl::StrCat("unknown artifact kind ", artifact.kind));
    if (absl::Status s = WriteFileDurably(dir / file_name, artifact.bytes); !s.ok()) return s;
    records.push_back({artifact.kind, dir / file_name, static_cast<int64_t>(artifact.bytes.size()), Sha256Hex(artifact.bytes)});
  }

  if (crash_point_hook_) crash_point_hook_("finish:files_written");
  std::lock_guard lock(mutex_);
  absl::StatusOr<int64_t> row_id = RowIdLocked(mission_id);
  if (!row_id.ok()) return row_id.status();
  absl::Status status = InTransaction(*db_, [&]() -> absl::Status {
    absl::StatusOr<Statement> update = db_->Prepare(
        "UPDATE missions SET state = ?, error = ?, summary = ?, end_time_us = ? WHERE row_id = ? AND state IN (?, ?);");
    if (!update.ok()) return update.status();
    update->Bind(1, static_cast<int64_t>(state)).Bind(2, error);
    if (summary != nullptr) update->BindBlob(3, summary->SerializeAsString()); else update->BindNull(3);
    update->Bind(4, NowMicros()).Bind(5, *row_id).Bind(6, static_cast<int64_t>(v1::Mission::PENDING))
        .Bind(7, static_cast<int64_t>(v1::Mission::RUNNING));
    if (absl::Status s = update->Run(); !s.ok()) return s;
    if (db_->Changes() != 1) return absl::FailedPreconditionError(absl::StrCat("mission '", mission_id, "' has already ended"));
    absl::StatusOr<Statement> insert = db_->Prepare(
        "INSERT OR REPLACE INTO artifacts (mission_row, kind, file_name, size_bytes, sha256) VALUES (?, ?, ?, ?, ?);");
    if (!insert.ok()) return insert.status();
    for (const ArtifactRecord& record : records) {
      insert->Reset();
      insert->Bind(1, *row_id).Bind(2, static_cast<int64_t>(record.kind)).Bind(3, record.path.filename().string())
          .Bind(4, record.size_bytes).Bind(5, record.sha256);
      if (absl::Status s = insert->Run(); !s.ok()) return s;
    }
    return InsertEvents(*db_, *row_id, final_events);
  });
  if (!status.ok()) return status;
  if (crash_point_hook_) crash_point_hook_("finish:committed");
  return ReadMissionLocked(*row_id);
}

absl::StatusOr<ArtifactRecord> MissionRepository::GetArtifact(absl::string_view mission_id, v1::ArtifactKind kind) {
  std::lock_guard lock(mutex_);
  absl::StatusOr<int64_t> row_id = RowIdLocked(mission_id);
  if (!row_id.ok()) return row_id.status();
  absl::StatusOr<Statement> stmt =
      db_->Prepare("SELECT file_name, size_bytes, sha256 FROM artifacts WHERE mission_row = ? AND kind = ?;");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, *row_id).Bind(2, static_cast<int64_t>(kind));
  absl::StatusOr<bool> row = stmt->Step();
  if (!row.ok()) return row.status();
  if (!*row) {
    return absl::NotFoundError(absl::StrCat("mission '", mission_id, "' has no ", v1::ArtifactKind_Name(kind),
                                            " artifact (yet)"));
  }
  return ArtifactRecord{kind, ArtifactDirectory(mission_id) / stmt->ColumnText(0), stmt->ColumnInt(1), stmt->ColumnText(2)};
}

absl::Status MissionRepository::DeleteMission(absl::string_view mission_id) {
  std::lock_guard lock(mutex_);
  absl::StatusOr<v1::Mission> mission = GetMissionLockedById(mission_id);
  if (!mission.ok()) return mission.status();
  if (!HasEnded(mission->state())) {
    return absl::FailedPreconditionError(absl::StrCat("mission '", mission_id, "' is ",
                                                      v1::Mission::State_Name(mission->state()),
                                                      "; cancel it before deleting it"));
  }
  absl::Status status = InTransaction(*db_, [&]() -> absl::Status {
    absl::StatusOr<Statement> remove = db_->Prepare("DELETE FROM missions WHERE mission_id = ?;");
    if (!remove.ok()) return remove.status();
    remove->Bind(1, mission_id);
    return remove->Run();
  });
  if (!status.ok()) return status;
  RemoveQuietly(ArtifactDirectory(mission_id));
  RemoveQuietly(UploadDirectory(mission_id));
  return absl::OkStatus();
}

absl::StatusOr<std::vector<std::string>> MissionRepository::RecoverUnfinishedMissions() {
  std::lock_guard lock(mutex_);
  absl::Status status = InTransaction(*db_, [&]() -> absl::Status {
    absl::StatusOr<Statement> update = db_->Prepare("UPDATE missions SET state = ? WHERE state = ?;");
    if (!update.ok()) return update.status();
    update->Bind(1, static_cast<int64_t>(v1::Mission::PENDING)).Bind(2, static_cast<int64_t>(v1::Mission::RUNNING));
    return update->Run();
  });
  if (!status.ok()) return status;
  absl::StatusOr<Statement> stmt = db_->Prepare("SELECT mission_id FROM missions WHERE state = ? ORDER BY row_id;");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, static_cast<int64_t>(v1::Mission::PENDING));
  std::vector<std::string> ids;
  for (;;) {
    absl::StatusOr<bool> row = stmt->Step();
    if (!row.ok()) return row.status();
    if (!*row) break;
    ids.push_back(stmt->ColumnText(0));
  }
  return ids;
}

absl::Status MissionRepository::CheckIntegrity() {
  std::lock_guard lock(mutex_);
  absl::StatusOr<Statement> stmt = db_->Prepare("PRAGMA integrity_check;");
  if (!stmt.ok()) return stmt.status();
  std::string report;
  for (;;) {
    absl::StatusOr<bool> row = stmt->Step();
    if (!row.ok()) return row.status();
    if (!*row) break;
    absl::StrAppend(&report, report.empty() ? "" : "; ", stmt->ColumnText(0));
  }
  if (report != "ok") return absl::DataLossError(absl::StrCat("integrity_check: ", report));
  return absl::OkStatus();
}

}  // namespace uavrecon::storage
