uavrecon_test(uavrecon_sim_world_test
  SOURCES texture_test.cc shapes_test.cc mesh_loader_test.cc ground_truth_test.cc scene_test.cc revolved_mesh_test.cc
  DEPS uavrecon_sim_world opencv_imgcodecs)
target_include_directories(uavrecon_sim_world_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
