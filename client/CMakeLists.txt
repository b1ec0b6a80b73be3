uavrecon_library(uavrecon_client
  SOURCES spec_command.cc mesh_command.cc spec_loading.cc render_command.cc run_command.cc compare_command.cc export_command.cc
          progress_printer.cc remote_connection.cc remote_commands.cc experiment_command.cc experiment_report.cc
          health_command.cc import_command.cc external_planner_host.cc sweep_spec.cc sweep_report.cc sweep_commands.cc evaluate_command.cc
  DEPS CLI11::CLI11 uavrecon_proto gRPC::grpc++ uavrecon_sim_spec uavrecon_sim_world uavrecon_sim_camera uavrecon_sim_mission uavrecon_sim_eval uavrecon_planner_link
  PRIVATE_DEPS opencv_imgcodecs absl::strings absl::str_format nlohmann_json::nlohmann_json)

add_executable(uavrecon main.cc)
target_link_libraries(uavrecon PRIVATE uavrecon_client uavrecon_sim_numerics)
uavrecon_warnings(uavrecon)
