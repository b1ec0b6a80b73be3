uavrecon_test(uavrecon_sim_slam_test
  SOURCES sequence.cc bundle_adjustment_test.cc descriptor_blur_test.cc epipolar_kernels_test.cc fast_corners_test.cc intensity_centroid_test.cc map_test.cc orb_extractor_test.cc pyramid_resize_test.cc reprojection_error_test.cc sorted_id_map_test.cc stereo_matcher_test.cc stereo_slam_test.cc
  DEPS uavrecon_sim_slam uavrecon_sim_camera uavrecon_sim_world uavrecon_sim_spec
       uavrecon_sim_geometry opencv_features2d)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_test(NAME uavrecon_sim_slam_avx2_file_exports_only_its_kernel
           COMMAND ${PROJECT_SOURCE_DIR}/tests/avx2_file_exports_only_its_kernel.sh $<TARGET_FILE:uavrecon_sim_slam>
                   fast_corners_avx2.cc.o "ScoreFastRowAvx2|FastCornerMasksAvx2")
  add_test(NAME uavrecon_sim_slam_blur_avx2_file_exports_only_its_kernel
           COMMAND ${PROJECT_SOURCE_DIR}/tests/avx2_file_exports_only_its_kernel.sh $<TARGET_FILE:uavrecon_sim_slam>
                   descriptor_blur_avx2.cc.o BlurImageAvx2)
  add_test(NAME uavrecon_sim_slam_epipolar_avx2_file_exports_only_its_kernel
           COMMAND ${PROJECT_SOURCE_DIR}/tests/avx2_file_exports_only_its_kernel.sh $<TARGET_FILE:uavrecon_sim_slam>
                   epipolar_avx2.cc.o NearEpipolarLineAvx2)
  add_test(NAME uavrecon_sim_slam_resize_avx2_file_exports_only_its_kernel
           COMMAND ${PROJECT_SOURCE_DIR}/tests/avx2_file_exports_only_its_kernel.sh $<TARGET_FILE:uavrecon_sim_slam>
                   pyramid_resize_avx2.cc.o "ResizeRowHorizontalAvx2|ResizeRowVerticalAvx2")
endif()
