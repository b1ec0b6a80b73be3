uavrecon_test(uavrecon_client_test
  SOURCES spec_command_test.cc
  DEPS uavrecon_sim_spec)
target_compile_definitions(uavrecon_client_test PRIVATE
  UAVRECON_CLI_PATH="$<TARGET_FILE:uavrecon>")
add_dependencies(uavrecon_client_test uavrecon)
