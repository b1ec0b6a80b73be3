cmake_minimum_required(VERSION 3.25)
# C is enabled because Debian's PCL pulls in VTK, whose MPI target needs it.
project(uavrecon VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(UAVRECON_BUILD_TESTS "Build the GoogleTest suite" ON)
# x86-64-v2 (SSE4.2, POPCNT; every x86-64 CPU since about 2009) gives hardware popcount for
# ORB descriptor distances and SSE4.1 rounding for texture sampling. It keeps Eigen's 16-byte
# alignment, so our code stays ABI-compatible with Debian's PCL (AVX, v3, would not).
set(UAVRECON_MARCH "x86-64-v2" CACHE STRING "-march for our code on x86_64 (empty: compiler default)")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND UAVRECON_MARCH)
  add_compile_options(-march=${UAVRECON_MARCH})
endif()
# Never fuse a*b+c into one FMA: with -march=native (or any -march with FMA) GCC would, and
# results would depend on the build machine. The portable build (x86-64-v2) has no FMA at all;
# this keeps other -march builds' scalar code rounding the same way (docs/determinism.md).
add_compile_options(-ffp-contract=off)
option(UAVRECON_BUILD_BENCH "Build the Google Benchmark programs" ON)
# `make fuzz`: a clang build of the fuzz targets with libFuzzer, AddressSanitizer and UBSan;
# every library is instrumented so the fuzzer sees coverage inside it (fuzz/CMakeLists.txt).
option(UAVRECON_LIBFUZZER "Build fuzz/ as libFuzzer targets (clang)" OFF)
# `make test-sanitize`: everything built with these sanitizers (for example
# "address,undefined"); undefined behaviour stops the program so that a test fails on it.
set(UAVRECON_SANITIZE "" CACHE STRING "-fsanitize= list for every target (empty: none)")
if(UAVRECON_SANITIZE)
  add_compile_options(-fsanitize=${UAVRECON_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${UAVRECON_SANITIZE})
endif()
if(UAVRECON_LIBFUZZER)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/UavreconTargets.cmake)

# Development only: module folders (e.g. "sim/planner") to leave out of this build tree while
# someone else is mid-change in them. CI and `make` build everything.
set(UAVRECON_SKIP_MODULES "" CACHE STRING "Module folders to leave out of this build tree")

# Dependencies, all from Debian 12 packages (deploy/install-deps.sh).
find_package(Threads REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Eigen3 CONFIG REQUIRED)
find_package(embree 3 CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
find_package(Bullet REQUIRED)
find_package(Open3D REQUIRED)
find_package(OpenMP REQUIRED)
find_package(octomap CONFIG REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common octree kdtree search filters features registration)

add_subdirectory(base)
add_subdirectory(proto)
add_subdirectory(sim/spec)
add_subdirectory(sim/geometry)
uavrecon_add_module(sim/numerics)
uavrecon_add_module(sim/world)
uavrecon_add_module(sim/camera)
uavrecon_add_module(sim/vehicle)
uavrecon_add_module(sim/planner)
uavrecon_add_module(sim/slam)
uavrecon_add_module(sim/eval)
uavrecon_add_module(sim/dense)
uavrecon_add_module(sim/occupancy)
uavrecon_add_module(sim/known_model)
uavrecon_add_module(sim/mission)
uavrecon_add_module(storage)
uavrecon_add_module(server)
uavrecon_add_module(client)
# The Python client and planner package (issue 21): sources copied and stubs generated into
# build/python.
add_subdirectory(clients/python)

if(UAVRECON_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
# After enable_testing(): the fuzz replays register as tests of the suite.
add_subdirectory(fuzz)

if(UAVRECON_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(bench)
endif()
