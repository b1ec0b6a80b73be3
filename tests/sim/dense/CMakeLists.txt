uavrecon_test(uavrecon_sim_dense_test
  SOURCES facing_views.cc stereo_depth_test.cc tsdf_model_test.cc dense_mapper_test.cc
  DEPS uavrecon_sim_dense uavrecon_sim_camera uavrecon_sim_world uavrecon_sim_spec
       uavrecon_sim_geometry uavrecon_sim_eval Open3D::Open3D)
