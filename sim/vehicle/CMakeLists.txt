# Fully-actuated hexarotor: Bullet rigid body, rotor allocation, SE(3) controller, wind,
# collision shapes. Bullet stays out of the public headers (bullet_obstacle.h is internal), so
# its include directory is private; its headers are SYSTEM so their warnings do not trip -Werror.
uavrecon_library(uavrecon_sim_vehicle
  SOURCES allocation.cc bullet_obstacle.cc controller.cc hexarotor.cc obstacle.cc wind.cc
  DEPS uavrecon_sim_spec uavrecon_sim_geometry uavrecon_proto Eigen3::Eigen absl::status
       absl::statusor absl::strings
  PRIVATE_DEPS uavrecon_base ${BULLET_LIBRARIES})
target_include_directories(uavrecon_sim_vehicle SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
