# GoogleTest suites, mirroring the source tree.
add_subdirectory(sim/spec)
add_subdirectory(client)
