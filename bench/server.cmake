# Service benchmarks (issue 8): GetMission throughput and latency percentiles from 8 client
# threads, and 200 concurrent WatchMission streams, against a server running one mission.
uavrecon_benchmark(server_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/server_bench.cc
  DEPS uavrecon_server uavrecon_sim_spec)
