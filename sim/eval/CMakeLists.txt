uavrecon_library(uavrecon_sim_eval
  SOURCES near_points.cc surface_metrics.cc icp_fitness.cc trajectory_metrics.cc region_recall.cc
  DEPS Eigen3::Eigen absl::statusor absl::flat_hash_map
  PRIVATE_DEPS uavrecon_base ${PCL_LIBRARIES} absl::strings absl::str_format)
target_include_directories(uavrecon_sim_eval SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(uavrecon_sim_eval PRIVATE ${PCL_DEFINITIONS})
# GCC 12 reports a false -Warray-bounds inside PCL's SVD transformation estimation template
# (an SSE load of an Eigen::Vector3f), instantiated here.
set_source_files_properties(icp_fitness.cc PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
