uavrecon_test(uavrecon_sim_mission_test
  SOURCES mission_runner_test.cc result_files_test.cc
  DEPS uavrecon_sim_mission uavrecon_sim_spec Open3D::Open3D
  LABELS mission
  WHOLE_BINARY)

# One process per test, so CTest runs these missions in parallel.
uavrecon_test(uavrecon_sim_mission_shapes_test
  SOURCES object_shapes_test.cc
  DEPS uavrecon_sim_mission uavrecon_sim_spec
  LABELS mission)

uavrecon_test(uavrecon_sim_mission_rules_test
  SOURCES section_rules_agree_test.cc
  DEPS uavrecon_sim_mission uavrecon_sim_spec)
