# Dense-model benchmarks (issue 17): stereo depth of one pair, fusion per keyframe, and the
# model's extraction as points and as a mesh, on rendered views of the reference cylinder.
uavrecon_benchmark(dense_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/dense_bench.cc
  DEPS uavrecon_sim_dense uavrecon_sim_camera uavrecon_sim_world uavrecon_sim_spec
       uavrecon_sim_geometry)
