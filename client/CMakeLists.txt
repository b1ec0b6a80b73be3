uavrecon_library(uavrecon_client
  SOURCES spec_command.cc
  DEPS CLI11::CLI11 uavrecon_sim_spec)

add_executable(uavrecon main.cc)
target_link_libraries(uavrecon PRIVATE uavrecon_client)
uavrecon_warnings(uavrecon)
