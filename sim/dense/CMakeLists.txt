# The dense surface model (issue 17): stereo depth per keyframe, fused into a TSDF (Open3D).
uavrecon_library(uavrecon_sim_dense
  SOURCES block_matcher.cc block_matcher_avx2.cc fusion_region.cc speckle_filter.cc stereo_depth.cc tsdf_blocks.cc tsdf_fusion.cc tsdf_fusion_avx2.cc tsdf_model.cc dense_mapper.cc
  DEPS uavrecon_proto uavrecon_sim_geometry uavrecon_sim_spec absl::status absl::statusor Eigen3::Eigen opencv_core
  PRIVATE_DEPS uavrecon_base opencv_calib3d opencv_imgproc absl::strings Open3D::Open3D OpenMP::OpenMP_CXX)
target_include_directories(uavrecon_sim_dense SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# The files with AVX2 code, called only on CPUs that have it (tsdf_fusion_lanes.h,
# block_matcher_avx2.cc).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(tsdf_fusion_avx2.cc block_matcher_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2")
endif()
