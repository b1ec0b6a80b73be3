# Mission benchmark (issue 7): real-time factor of the reference mission on one core, the
# share of each stage, and the peak resident memory.
uavrecon_benchmark(mission_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mission_bench.cc
  DEPS uavrecon_sim_mission uavrecon_sim_spec)
