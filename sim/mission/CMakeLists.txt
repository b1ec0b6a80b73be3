uavrecon_library(uavrecon_sim_mission
  SOURCES mission_runner.cc mission_loop.cc mission_loop_dense.cc frame_pipeline.cc image_work.cc result_files.cc result_folder.cc cloud_evaluation.cc
  DEPS uavrecon_sim_spec uavrecon_sim_world uavrecon_sim_camera uavrecon_sim_vehicle
       uavrecon_sim_slam uavrecon_sim_dense uavrecon_sim_occupancy uavrecon_sim_planner uavrecon_sim_known_model uavrecon_sim_eval absl::statusor
  PRIVATE_DEPS uavrecon_sim_numerics absl::strings absl::str_format nlohmann_json::nlohmann_json)
