find_package(SQLite3 REQUIRED)
uavrecon_library(uavrecon_storage
  SOURCES sqlite_database.cc migrations.cc artifact_files.cc list_query.cc mission_repository.cc
  DEPS uavrecon_proto absl::status absl::statusor absl::time
  # SQLite is private: sqlite_database.h keeps sqlite3.h out of the public headers.
  PRIVATE_DEPS SQLite::SQLite3 absl::strings absl::str_format)
