# Header-only frames, angles and the pose setpoint shared by the sim modules.
add_library(uavrecon_sim_geometry INTERFACE)
target_include_directories(uavrecon_sim_geometry INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(uavrecon_sim_geometry INTERFACE Eigen3::Eigen)
