# Google Benchmark programs (`make bench` runs them all).
# Each module's benchmarks live in their own file, included here.
if(NOT "sim/camera" IN_LIST UAVRECON_SKIP_MODULES)
  include(${CMAKE_CURRENT_SOURCE_DIR}/camera.cmake OPTIONAL)
endif()
if(NOT "sim/vehicle" IN_LIST UAVRECON_SKIP_MODULES)
  include(${CMAKE_CURRENT_SOURCE_DIR}/vehicle.cmake OPTIONAL)
endif()
if(NOT "sim/planner" IN_LIST UAVRECON_SKIP_MODULES)
  include(${CMAKE_CURRENT_SOURCE_DIR}/planner.cmake OPTIONAL)
endif()
if(NOT "sim/slam" IN_LIST UAVRECON_SKIP_MODULES)
  include(${CMAKE_CURRENT_SOURCE_DIR}/slam.cmake OPTIONAL)
endif()
