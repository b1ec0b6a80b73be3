uavrecon_library(uavrecon_sim_numerics
  SOURCES portable_libm.cc numerics_mode.cc numerics_report.cc
  DEPS uavrecon_proto absl::status absl::statusor
  PRIVATE_DEPS uavrecon_base opencv_core absl::strings)
target_include_directories(uavrecon_sim_numerics SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# The report names the -march of this build; -ffp-contract=off is set for every target.
target_compile_definitions(uavrecon_sim_numerics PRIVATE UAVRECON_BUILD_MARCH="${UAVRECON_MARCH}")
