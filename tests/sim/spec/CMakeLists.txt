uavrecon_test(uavrecon_sim_spec_test
  SOURCES defaults_test.cc json_test.cc validate_test.cc fuzz_test.cc cost_test.cc advice_test.cc
  DEPS uavrecon_sim_spec)
