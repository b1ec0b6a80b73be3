uavrecon_test(uavrecon_client_test
  SOURCES spec_command_test.cc
  DEPS uavrecon_sim_spec nlohmann_json::nlohmann_json)
target_compile_definitions(uavrecon_client_test PRIVATE
  UAVRECON_CLI_PATH="$<TARGET_FILE:uavrecon>")
add_dependencies(uavrecon_client_test uavrecon)

uavrecon_test(uavrecon_client_remote_test
  SOURCES remote_commands_test.cc
  DEPS nlohmann_json::nlohmann_json
  WHOLE_BINARY)
target_compile_definitions(uavrecon_client_remote_test PRIVATE
  UAVRECON_CLI_PATH="$<TARGET_FILE:uavrecon>" UAVRECON_SERVER_PATH="$<TARGET_FILE:uavrecon-server>"
  UAVRECON_TLS_TESTDATA="${PROJECT_SOURCE_DIR}/tests/server/auth/testdata")
add_dependencies(uavrecon_client_remote_test uavrecon uavrecon-server)

uavrecon_test(uavrecon_client_experiment_test
  SOURCES experiment_report_test.cc
  DEPS uavrecon_client)

uavrecon_test(uavrecon_client_sweep_test
  SOURCES sweep_spec_test.cc sweep_report_test.cc
  DEPS uavrecon_client nlohmann_json::nlohmann_json)
target_compile_definitions(uavrecon_client_sweep_test PRIVATE UAVRECON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

uavrecon_test(uavrecon_client_connection_test
  SOURCES remote_connection_test.cc
  DEPS uavrecon_client)
