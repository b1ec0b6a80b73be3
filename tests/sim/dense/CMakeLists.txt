uavrecon_test(uavrecon_sim_dense_test
  SOURCES facing_views.cc block_matcher_test.cc fusion_region_test.cc speckle_filter_test.cc tsdf_blocks_test.cc stereo_depth_test.cc tsdf_fusion_test.cc tsdf_model_test.cc dense_mapper_test.cc
  DEPS uavrecon_sim_dense uavrecon_sim_camera uavrecon_sim_world uavrecon_sim_spec
       uavrecon_sim_geometry uavrecon_sim_eval Open3D::Open3D)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_test(NAME uavrecon_sim_dense_avx2_file_exports_only_its_kernel
           COMMAND ${PROJECT_SOURCE_DIR}/tests/avx2_file_exports_only_its_kernel.sh $<TARGET_FILE:uavrecon_sim_dense>
                   tsdf_fusion_avx2.cc.o FuseUnitAvx2)
  add_test(NAME uavrecon_sim_dense_block_matcher_avx2_file_exports_only_its_kernel
           COMMAND ${PROJECT_SOURCE_DIR}/tests/avx2_file_exports_only_its_kernel.sh $<TARGET_FILE:uavrecon_sim_dense>
                   block_matcher_avx2.cc.o MatchBlocksAvx2)
endif()
