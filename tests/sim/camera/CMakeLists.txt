uavrecon_test(uavrecon_sim_camera_test
  SOURCES ray_batch_test.cc renderer_test.cc round_object_test.cc row_classes_test.cc shading_test.cc silhouette_test.cc texture_richness_test.cc mesh_top_texture_test.cc
  DEPS uavrecon_sim_camera uavrecon_sim_spec opencv_calib3d opencv_features2d opencv_imgproc)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_test(NAME uavrecon_sim_camera_avx2_file_exports_only_its_kernel
           COMMAND ${PROJECT_SOURCE_DIR}/tests/avx2_file_exports_only_its_kernel.sh $<TARGET_FILE:uavrecon_sim_camera>
                   round_object_avx2.cc.o IntersectRoundObjectRowAvx2)
  add_test(NAME uavrecon_sim_camera_shading_avx2_file_exports_only_its_kernels
           COMMAND ${PROJECT_SOURCE_DIR}/tests/avx2_file_exports_only_its_kernel.sh $<TARGET_FILE:uavrecon_sim_camera>
                   shading_avx2.cc.o "TraceRowToGroundAvx2|PrepareSurfaceRowAvx2")
  add_test(NAME uavrecon_sim_camera_row_classes_avx2_file_exports_only_its_kernel
           COMMAND ${PROJECT_SOURCE_DIR}/tests/avx2_file_exports_only_its_kernel.sh $<TARGET_FILE:uavrecon_sim_camera>
                   row_classes_avx2.cc.o ClassifyRowBlocksAvx2)
endif()
