uavrecon_test(uavrecon_sim_planner_test
  SOURCES
    polar_trajectory_test.cc
    voxel_density_test.cc
    nbv_positioning_test.cc
    nbv_ordering_test.cc
    termination_test.cc
    coverage_planner_test.cc
    nbv_pipeline_test.cc
    planner_spec_test.cc
    first_flight_test.cc
    coverage_views_test.cc
    known_model_planner_test.cc
    takeoff_return_test.cc
    external_safety_test.cc
    external_planner_test.cc
  DEPS uavrecon_sim_planner uavrecon_sim_spec)
