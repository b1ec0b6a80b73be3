# Helpers that give every uavrecon target the same shape: one library per folder, named after
# its path (sim/spec -> uavrecon_sim_spec), includes by path from the repository root, and
# warnings as errors for our own code (generated code is compiled without -Werror).

function(uavrecon_warnings target)
  # The fuzz build (clang) and the sanitizer builds warn where the ordinary build does not
  # (clang's own warnings; GCC's maybe-uninitialized false positives under ASan inside
  # libstdc++): reported there, not fatal.
  if(UAVRECON_LIBFUZZER OR UAVRECON_SANITIZE)
    target_compile_options(${target} PRIVATE -Wall -Wextra)
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  endif()
endfunction()

# uavrecon_library(NAME SOURCES a.cc b.cc DEPS public_deps... PRIVATE_DEPS private_deps...)
function(uavrecon_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  uavrecon_warnings(${name})
endfunction()

# uavrecon_test(NAME SOURCES a_test.cc DEPS libs... [WHOLE_BINARY]): a GoogleTest binary
# registered with CTest, one CTest test per TEST by default. Its main (tests/test_main.cc)
# pins glibc's math functions first, as the server's and the CLI's do, so that results
# measured by a test are the same on every x86-64 CPU. WHOLE_BINARY registers the binary
# as one CTest test instead, for suites whose tests share an expensive SetUpTestSuite (a
# mission run) that per-test processes would repeat.
function(uavrecon_test name)
  cmake_parse_arguments(ARG "WHOLE_BINARY" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock uavrecon_test_main)
  uavrecon_warnings(${name})
  if(ARG_WHOLE_BINARY)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()

# uavrecon_benchmark(NAME SOURCES a_bench.cc DEPS libs...): main is bench/bench_main.cc (the
# portable math functions, as the programs being measured use them).
function(uavrecon_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark uavrecon_bench_main)
  uavrecon_warnings(${name})
endfunction()

# add_subdirectory(path) unless path is in UAVRECON_SKIP_MODULES (development only).
macro(uavrecon_add_module path)
  if(NOT "${path}" IN_LIST UAVRECON_SKIP_MODULES)
    add_subdirectory(${path})
  endif()
endmacro()
