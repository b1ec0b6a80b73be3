uavrecon_test(uavrecon_proto_test
  SOURCES artifact_kinds_test.cc json_test.cc
  DEPS uavrecon_proto absl::strings)
