uavrecon_test(uavrecon_sim_occupancy_test
  SOURCES occupancy_map_test.cc frontier_test.cc view_gain_test.cc
  DEPS uavrecon_sim_occupancy)
