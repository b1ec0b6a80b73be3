# Header-only: UAVRECON_CHECK (check.h), the preconditions every build type checks,
# TruncateUtf8 (utf8.h), cutting client text without breaking a character, and CpuHasAvx2
# (cpu_features.h), for kernels that choose their instructions at run time.
add_library(uavrecon_base INTERFACE)
target_include_directories(uavrecon_base INTERFACE ${PROJECT_SOURCE_DIR})
