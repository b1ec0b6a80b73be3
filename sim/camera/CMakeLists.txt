uavrecon_library(uavrecon_sim_camera
  SOURCES stereo_camera.cc shading.cc row_classes.cc row_classes_avx2.cc ray_batch.cc round_object.cc round_object_avx2.cc shading_avx2.cc silhouette.cc renderer.cc
  DEPS uavrecon_sim_world uavrecon_sim_geometry opencv_core embree absl::statusor
  PRIVATE_DEPS uavrecon_base absl::strings)
target_include_directories(uavrecon_sim_camera SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# The files with AVX2 code, called only on CPUs that have it (round_object_lanes.h, row_classes_avx2.cc,
# shading_avx2.cc). No -mfma: fused multiply-adds would round differently from the SSE4.1
# and scalar kernels.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(round_object_avx2.cc shading_avx2.cc row_classes_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2")
endif()
