uavrecon_test(uavrecon_planner_link_test
  SOURCES planner_slot_test.cc planner_link_service_test.cc
  DEPS uavrecon_planner_link uavrecon_sim_spec absl::strings)
