# Structural test of the Kubernetes manifests (deploy/k8s): Debian's python3 with python3-yaml
# (deploy/install-deps.sh), not a pyenv shim. Counts the shipped sweep with the built CLI and
# starts the built server with the Deployment's arguments.
find_program(UAVRECON_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT UAVRECON_SYSTEM_PYTHON)
  message(WARNING "/usr/bin/python3 not found: the Kubernetes manifest test is not registered")
  return()
endif()

add_test(NAME k8s_manifests_test
  COMMAND ${UAVRECON_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/k8s_manifests_test.py
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(k8s_manifests_test PROPERTIES
  ENVIRONMENT "UAVRECON_CLI=$<TARGET_FILE:uavrecon>;UAVRECON_SERVER_BIN=$<TARGET_FILE:uavrecon-server>"
  TIMEOUT 300
  LABELS deploy)
