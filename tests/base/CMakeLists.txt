uavrecon_test(uavrecon_base_test
  SOURCES check_test.cc
  DEPS uavrecon_base)
