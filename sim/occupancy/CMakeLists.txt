# Observed, free and unknown space for the coverage planner (issue 19): OctoMap fed with the
# dense model's depth maps, surface frontier voxels and view visibility.
uavrecon_library(uavrecon_sim_occupancy
  SOURCES occupancy_map.cc frontier.cc view_gain.cc
  DEPS uavrecon_sim_geometry absl::status absl::statusor Eigen3::Eigen opencv_core
  PRIVATE_DEPS absl::strings octomap octomath)
target_include_directories(uavrecon_sim_occupancy SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
