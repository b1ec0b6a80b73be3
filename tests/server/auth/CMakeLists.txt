uavrecon_test(uavrecon_server_auth_test
  SOURCES token_table_test.cc tls_files_test.cc
  DEPS uavrecon_server_auth absl::strings)
target_compile_definitions(uavrecon_server_auth_test PRIVATE
  UAVRECON_TLS_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/testdata")
