add_subdirectory(auth)
add_subdirectory(planner_link)

uavrecon_library(uavrecon_server
  SOURCES asset_policy.cc event_hub.cc watch_queue.cc replay_buffer.cc mission_worker_pool.cc server_log.cc
          mission_executor.cc mission_service.cc stream_reactors.cc recon_service.cc recon_server.cc
          result_import.cc host_port.cc
  DEPS uavrecon_storage uavrecon_sim_mission uavrecon_proto uavrecon_server_auth uavrecon_planner_link gRPC::grpc++ absl::status absl::time
  PRIVATE_DEPS uavrecon_sim_spec uavrecon_sim_world uavrecon_sim_eval absl::strings absl::str_format)
# The reflection plugin registers itself from a static initialiser in its shared library;
# --no-as-needed keeps the library linked although no symbol of it is referenced directly.
target_link_libraries(uavrecon_server PUBLIC -Wl,--no-as-needed gRPC::grpc++_reflection -Wl,--as-needed)

add_subdirectory(http)

add_executable(uavrecon-server server_main.cc)
target_link_libraries(uavrecon-server PRIVATE uavrecon_server uavrecon_server_http uavrecon_sim_numerics CLI11::CLI11)
# The viewer's files ship with the sources; --web-dir overrides.
target_compile_definitions(uavrecon-server PRIVATE UAVRECON_DEFAULT_WEB_DIR="${PROJECT_SOURCE_DIR}/web")
uavrecon_warnings(uavrecon-server)
