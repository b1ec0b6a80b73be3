# Coverage planner (issue 6): helix baselines, the thesis's density-NBV method and NBV+.
# PCL stays private: only voxel_density.cc includes it.
uavrecon_library(uavrecon_sim_planner
  SOURCES
    polar_trajectory.cc
    voxel_density.cc
    nbv_positioning.cc
    nbv_ordering.cc
    nbv_pipeline.cc
    first_flight.cc
    coverage_views.cc
    takeoff_return.cc
    plan_proto.cc
    known_model_planner.cc
    external_safety.cc
    external_planner.cc
    termination.cc
    planner_spec.cc
    coverage_planner.cc
    planner.cc
  DEPS uavrecon_sim_spec uavrecon_sim_geometry uavrecon_sim_occupancy uavrecon_proto absl::status absl::statusor
       absl::strings Eigen3::Eigen
  PRIVATE_DEPS uavrecon_base ${PCL_LIBRARIES})
target_include_directories(uavrecon_sim_planner SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(uavrecon_sim_planner PRIVATE ${PCL_DEFINITIONS})
