uavrecon_library(uavrecon_sim_world
  SOURCES texture.cc texture_avx2.cc procedural_textures.cc shapes.cc mesh_loader.cc revolved_mesh.cc ground_truth.cc portable_triangles.cc scene.cc
  DEPS uavrecon_sim_spec uavrecon_sim_geometry embree Eigen3::Eigen absl::status absl::statusor
  PRIVATE_DEPS uavrecon_base uavrecon_sim_numerics assimp::assimp opencv_core opencv_imgproc opencv_imgcodecs absl::strings)
target_include_directories(uavrecon_sim_world SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# texture_avx2.cc holds AVX2 code, called only on CPUs that have it. No -mfma: fused
# multiply-adds would round differently from the SSE4.1 and scalar paths.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(texture_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2")
endif()
