uavrecon_library(uavrecon_sim_camera
  SOURCES stereo_camera.cc shading.cc round_object.cc renderer.cc
  DEPS uavrecon_sim_world uavrecon_sim_geometry opencv_core embree absl::statusor
  PRIVATE_DEPS absl::strings)
target_include_directories(uavrecon_sim_camera SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
