uavrecon_test(uavrecon_sim_numerics_test
  SOURCES portable_libm_test.cc numerics_mode_test.cc numerics_report_test.cc
  DEPS uavrecon_sim_numerics)

# Six short missions through the CLI (two at a time): one CTest test.
uavrecon_test(uavrecon_sim_numerics_cross_isa_test
  SOURCES cross_isa_mission_test.cc
  DEPS nlohmann_json::nlohmann_json
  LABELS mission
  WHOLE_BINARY)
target_compile_definitions(uavrecon_sim_numerics_cross_isa_test PRIVATE
  UAVRECON_CLI_PATH="$<TARGET_FILE:uavrecon>")
add_dependencies(uavrecon_sim_numerics_cross_isa_test uavrecon)
