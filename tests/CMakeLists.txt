# GoogleTest suites, mirroring the source tree.
add_subdirectory(sim/spec)
add_subdirectory(sim/geometry)
add_subdirectory(sim/world)
add_subdirectory(sim/camera)
add_subdirectory(sim/vehicle)
add_subdirectory(sim/planner)
add_subdirectory(client)
