uavrecon_library(uavrecon_client
  SOURCES spec_command.cc spec_loading.cc render_command.cc
  DEPS CLI11::CLI11 uavrecon_sim_spec uavrecon_sim_world uavrecon_sim_camera
  PRIVATE_DEPS opencv_imgcodecs absl::strings)

add_executable(uavrecon main.cc)
target_link_libraries(uavrecon PRIVATE uavrecon_client)
uavrecon_warnings(uavrecon)
