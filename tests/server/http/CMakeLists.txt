uavrecon_test(uavrecon_server_http_test
  SOURCES http_gateway_test.cc request_guard_test.cc connection_table_test.cc guarded_server_test.cc http_auth_test.cc
  DEPS uavrecon_server_http uavrecon_server_test_support uavrecon_storage nlohmann_json::nlohmann_json absl::strings)
target_compile_definitions(uavrecon_server_http_test PRIVATE
  UAVRECON_TLS_TESTDATA="${PROJECT_SOURCE_DIR}/tests/server/auth/testdata")
