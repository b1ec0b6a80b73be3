# COVERAGE_NBV benchmarks (issue 19): occupancy insertion per keyframe and one planning round on
# the occupancy map the reference mission's first flight leaves.
uavrecon_benchmark(coverage_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/coverage_bench.cc
  DEPS uavrecon_sim_planner uavrecon_sim_occupancy uavrecon_sim_dense uavrecon_sim_camera uavrecon_sim_world
       uavrecon_sim_spec uavrecon_sim_geometry)

# The known-model baseline (issue 24): its whole plan before take-off on the reference cylinder.
uavrecon_benchmark(known_model_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/known_model_bench.cc
  DEPS uavrecon_sim_known_model uavrecon_sim_mission uavrecon_sim_planner uavrecon_sim_camera uavrecon_sim_world uavrecon_sim_spec)
