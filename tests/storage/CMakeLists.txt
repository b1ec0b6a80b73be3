uavrecon_test(uavrecon_storage_test
  SOURCES sqlite_database_test.cc migrations_test.cc list_query_test.cc artifact_files_test.cc
          mission_repository_test.cc
  DEPS uavrecon_storage absl::strings)
