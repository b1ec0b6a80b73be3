# GoogleTest suites, mirroring the source tree.
add_subdirectory(sim/spec)
add_subdirectory(sim/geometry)
uavrecon_add_module(sim/world)
uavrecon_add_module(sim/camera)
uavrecon_add_module(sim/vehicle)
uavrecon_add_module(sim/planner)
add_subdirectory(client)
