uavrecon_test(uavrecon_sim_slam_test
  SOURCES sequence.cc bundle_adjustment_test.cc fast_corners_test.cc map_test.cc orb_extractor_test.cc stereo_matcher_test.cc stereo_slam_test.cc
  DEPS uavrecon_sim_slam uavrecon_sim_camera uavrecon_sim_world uavrecon_sim_spec
       uavrecon_sim_geometry opencv_features2d)
