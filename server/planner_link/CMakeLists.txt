# PlannerLink (issue 21): the mission's end of the external planner protocol, shared by the
# server and the CLI's embedded runs.
uavrecon_library(uavrecon_planner_link
  SOURCES planner_slot.cc planner_link_service.cc
  DEPS uavrecon_sim_planner uavrecon_proto uavrecon_server_auth gRPC::grpc++ absl::status absl::statusor
  PRIVATE_DEPS uavrecon_base absl::strings absl::str_format)
