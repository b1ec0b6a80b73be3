# The dense surface model (issue 17): stereo depth per keyframe, fused into a TSDF (Open3D).
uavrecon_library(uavrecon_sim_dense
  SOURCES stereo_depth.cc tsdf_model.cc dense_mapper.cc
  DEPS uavrecon_proto uavrecon_sim_geometry uavrecon_sim_spec absl::status absl::statusor Eigen3::Eigen opencv_core
  PRIVATE_DEPS opencv_calib3d opencv_imgproc absl::strings Open3D::Open3D OpenMP::OpenMP_CXX)
target_include_directories(uavrecon_sim_dense SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
