# Stereo visual SLAM after ORB-SLAM2 (issue 5). Knows nothing of world, vehicle or ground truth.
uavrecon_library(uavrecon_sim_slam
  SOURCES
    descriptor_blur.cc
    descriptor_blur_avx2.cc
    epipolar_avx2.cc
    fast_corners.cc
    fast_corners_avx2.cc
    intensity_centroid.cc
    intensity_centroid_avx2.cc
    orb_extractor.cc
    pyramid_resize.cc
    pyramid_resize_avx2.cc
    stereo_matcher.cc
    frame.cc
    map.cc
    projection_matcher.cc
    pose_optimizer.cc
    bundle_adjustment.cc
    local_bundle_adjuster.cc
    keyframe_triangulator.cc
    local_mapper.cc
    relocalizer.cc
    tracking.cc
    stereo_slam.cc
  DEPS uavrecon_proto uavrecon_sim_geometry uavrecon_sim_spec absl::status absl::statusor Eigen3::Eigen opencv_core
  PRIVATE_DEPS uavrecon_base opencv_imgproc opencv_calib3d absl::strings absl::flat_hash_map absl::flat_hash_set absl::inlined_vector)
target_include_directories(uavrecon_sim_slam SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# The files with AVX2 code, called only on CPUs that have it (fast_corners_lanes.h,
# descriptor_blur_lanes.h, epipolar_kernels.h, pyramid_resize_kernels.h,
# intensity_centroid_kernels.h).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(fast_corners_avx2.cc descriptor_blur_avx2.cc epipolar_avx2.cc pyramid_resize_avx2.cc
                              intensity_centroid_avx2.cc
                              PROPERTIES COMPILE_OPTIONS "-mavx2")
endif()
