find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
uavrecon_library(uavrecon_storage
  SOURCES sqlite_database.cc migrations.cc artifact_files.cc list_query.cc mission_repository.cc
  DEPS uavrecon_proto SQLite::SQLite3 absl::status absl::statusor absl::time
  PRIVATE_DEPS OpenSSL::Crypto absl::strings absl::str_format)
