uavrecon_test(uavrecon_base_test
  SOURCES check_test.cc utf8_test.cc
  DEPS uavrecon_base)
