uavrecon_benchmark(camera_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/camera_bench.cc
  DEPS uavrecon_sim_camera uavrecon_sim_spec)
