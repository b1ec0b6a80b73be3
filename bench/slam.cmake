# SLAM benchmarks (issue 5): per-stage time per 640x480 stereo frame and local BA per keyframe.
uavrecon_benchmark(slam_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/slam_bench.cc
  DEPS uavrecon_sim_slam uavrecon_sim_camera uavrecon_sim_world uavrecon_sim_spec
       uavrecon_sim_geometry)
