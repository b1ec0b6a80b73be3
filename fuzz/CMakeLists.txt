# Fuzz targets of what clients send (issue 22): spec JSON, HTTP inputs, imported result files.
# In the ordinary build each links replay_main.cc and runs in the suite as a short,
# deterministic fuzz run (label fuzz). With -DUAVRECON_LIBFUZZER=ON (clang, `make fuzz`) they
# are libFuzzer binaries with AddressSanitizer and UBSan, for long coverage-guided runs.
function(uavrecon_fuzzer name)
  cmake_parse_arguments(ARG "" "RUNS" "DEPS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  if(UAVRECON_LIBFUZZER)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${name} PRIVATE replay_main.cc)
    uavrecon_warnings(${name})
    if(UAVRECON_BUILD_TESTS)
      add_test(NAME ${name}_short_run
               COMMAND ${name} -runs=${ARG_RUNS} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
      set_tests_properties(${name}_short_run PROPERTIES LABELS fuzz)
    endif()
  endif()
endfunction()

uavrecon_fuzzer(spec_json_fuzzer RUNS 50000 DEPS uavrecon_sim_spec)
uavrecon_fuzzer(http_input_fuzzer RUNS 50000 DEPS uavrecon_server_http uavrecon_sim_spec)
uavrecon_fuzzer(result_import_fuzzer RUNS 200000 DEPS uavrecon_sim_mission)
uavrecon_fuzzer(planner_answer_fuzzer RUNS 3000 DEPS uavrecon_sim_planner uavrecon_sim_spec uavrecon_base)
