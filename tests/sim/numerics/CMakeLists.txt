uavrecon_test(uavrecon_sim_numerics_test
  SOURCES portable_libm_test.cc numerics_report_test.cc
  DEPS uavrecon_sim_numerics)
