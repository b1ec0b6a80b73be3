uavrecon_test(uavrecon_sim_vehicle_test
  SOURCES allocation_test.cc controller_test.cc hexarotor_collision_test.cc
          hexarotor_flight_test.cc obstacle_test.cc wind_test.cc
  DEPS uavrecon_sim_vehicle)
