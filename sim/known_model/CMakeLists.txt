# The known-model coverage baseline (issue 24): the one planner that is given the true mesh.
# It plans before take-off from the scene's Embree BVH; sim/planner only flies the tour.
uavrecon_library(uavrecon_sim_known_model
  SOURCES sample_visibility.cc known_model_plan.cc
  DEPS uavrecon_sim_world uavrecon_sim_planner uavrecon_sim_geometry uavrecon_proto absl::status absl::statusor
       Eigen3::Eigen
  PRIVATE_DEPS uavrecon_base absl::strings)
