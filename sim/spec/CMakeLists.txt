uavrecon_library(uavrecon_sim_spec
  SOURCES defaults.cc json.cc validate.cc section_rules.cc cost.cc advice.cc
  DEPS uavrecon_proto absl::status absl::statusor absl::strings
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
