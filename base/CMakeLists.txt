# Header-only: UAVRECON_CHECK (check.h), the preconditions every build type checks.
add_library(uavrecon_base INTERFACE)
target_include_directories(uavrecon_base INTERFACE ${PROJECT_SOURCE_DIR})
