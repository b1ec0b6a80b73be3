uavrecon_library(uavrecon_sim_world
  SOURCES texture.cc procedural_textures.cc shapes.cc mesh_loader.cc revolved_mesh.cc ground_truth.cc portable_triangles.cc scene.cc
  DEPS uavrecon_sim_spec uavrecon_sim_geometry embree Eigen3::Eigen absl::status absl::statusor
  PRIVATE_DEPS uavrecon_base uavrecon_sim_numerics assimp::assimp opencv_core opencv_imgproc opencv_imgcodecs absl::strings)
target_include_directories(uavrecon_sim_world SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
