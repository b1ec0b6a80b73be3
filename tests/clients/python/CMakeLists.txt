# The Python package's tests (clients/python, issue 21): pytest with Debian's python3 (the
# packages of deploy/install-deps.sh, not a pyenv shim), against the built package in
# build/python, the built CLI and server.
find_program(UAVRECON_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT UAVRECON_SYSTEM_PYTHON OR NOT TARGET uavrecon_python)
  message(WARNING "/usr/bin/python3 or the Python package is missing: the Python client tests are not registered")
  return()
endif()

foreach(suite test_planner test_client)
  add_test(NAME python_${suite}
    COMMAND ${UAVRECON_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${suite}.py
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_${suite} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;UAVRECON_CLI=$<TARGET_FILE:uavrecon>;UAVRECON_SERVER_BIN=$<TARGET_FILE:uavrecon-server>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 900
    LABELS python)
endforeach()
