# PCL's PLY reader checks that users of PCL read the dense files unchanged (issue 17); only
# this test links pcl_io.
find_package(PCL 1.13 REQUIRED COMPONENTS io)
uavrecon_test(uavrecon_sim_mission_test
  SOURCES mission_runner_test.cc result_files_test.cc
  DEPS uavrecon_sim_mission uavrecon_sim_spec Open3D::Open3D ${PCL_IO_LIBRARIES}
  LABELS mission
  WHOLE_BINARY)
target_include_directories(uavrecon_sim_mission_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# One process per test, so CTest runs these missions in parallel.
uavrecon_test(uavrecon_sim_mission_shapes_test
  SOURCES object_shapes_test.cc
  DEPS uavrecon_sim_mission uavrecon_sim_spec
  LABELS mission)

uavrecon_test(uavrecon_sim_mission_job_lane_test
  SOURCES job_lane_test.cc
  DEPS uavrecon_sim_mission)

# Two threads give the one-thread bytes where the dense model's lane is drained mid-mission.
uavrecon_test(uavrecon_sim_mission_two_threads_test
  SOURCES two_threads_test.cc
  DEPS uavrecon_sim_mission uavrecon_sim_spec
  LABELS mission)

uavrecon_test(uavrecon_sim_mission_rules_test
  SOURCES section_rules_agree_test.cc
  DEPS uavrecon_sim_mission uavrecon_sim_spec)

# Issue 18: objects of other sizes and shapes, one process per test.
uavrecon_test(uavrecon_sim_mission_any_object_test
  SOURCES any_object_test.cc
  DEPS uavrecon_sim_mission uavrecon_sim_spec uavrecon_sim_world
  LABELS mission)

# Issue 19: a whole COVERAGE_NBV mission on the reference cylinder.
uavrecon_test(uavrecon_sim_mission_coverage_test
  SOURCES coverage_mission_test.cc
  DEPS uavrecon_sim_mission uavrecon_sim_spec
  LABELS mission)

# Issue 24: a whole KNOWN_MODEL_COVERAGE mission on the reference cylinder.
uavrecon_test(uavrecon_sim_mission_known_model_test
  SOURCES known_model_mission_test.cc
  DEPS uavrecon_sim_mission uavrecon_sim_spec
  LABELS mission)

# The right image's parts, shared by two threads, give one thread's bytes.
uavrecon_test(uavrecon_sim_mission_image_work_test
  SOURCES image_work_test.cc
  DEPS uavrecon_sim_mission uavrecon_sim_spec uavrecon_sim_world uavrecon_sim_camera uavrecon_sim_slam)
