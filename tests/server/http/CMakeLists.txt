uavrecon_test(uavrecon_server_http_test
  SOURCES http_gateway_test.cc request_guard_test.cc
  DEPS uavrecon_server_http uavrecon_server_test_support uavrecon_storage nlohmann_json::nlohmann_json absl::strings)
