add_library(uavrecon_server_test_support STATIC server_test_support.cc)
target_link_libraries(uavrecon_server_test_support PUBLIC uavrecon_server uavrecon_sim_spec GTest::gtest)
uavrecon_warnings(uavrecon_server_test_support)

uavrecon_test(uavrecon_server_test
  SOURCES server_units_test.cc recon_service_test.cc recon_service_errors_test.cc result_import_test.cc
          recon_server_test.cc mission_service_test.cc event_hub_test.cc recon_service_auth_test.cc
  DEPS uavrecon_server_test_support uavrecon_storage uavrecon_sim_mission absl::strings)
target_compile_definitions(uavrecon_server_test PRIVATE
  UAVRECON_TLS_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/auth/testdata")

uavrecon_test(uavrecon_server_process_test
  SOURCES server_process_test.cc
  DEPS uavrecon_server_test_support uavrecon_storage absl::strings)
target_compile_definitions(uavrecon_server_process_test PRIVATE
  UAVRECON_SERVER_PATH="$<TARGET_FILE:uavrecon-server>")
add_dependencies(uavrecon_server_process_test uavrecon-server)

add_subdirectory(auth)
add_subdirectory(planner_link)
add_subdirectory(http)
