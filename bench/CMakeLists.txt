# Google Benchmark programs (`make bench` runs them all).
# Each module's benchmarks live in their own file, included here.
include(${CMAKE_CURRENT_SOURCE_DIR}/camera.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/vehicle.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/planner.cmake OPTIONAL)
