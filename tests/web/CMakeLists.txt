# Browser tests of the web viewer (web/) against a real uavrecon-server: Debian's chromium
# driven by playwright-core (web/package.json, installed by `make web`), run by `node --test`.
find_program(UAVRECON_NODE node)
if(NOT UAVRECON_NODE)
  message(WARNING "node not found: the web viewer browser test is not registered")
  return()
endif()

add_test(NAME web_viewer_browser_test
  COMMAND ${UAVRECON_NODE} --test --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/viewer.test.mjs
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(web_viewer_browser_test PROPERTIES
  ENVIRONMENT "UAVRECON_SERVER=$<TARGET_FILE:uavrecon-server>;UAVRECON_WEB_DIR=${PROJECT_SOURCE_DIR}/web;UAVRECON_WEB_ARTIFACTS=${CMAKE_BINARY_DIR}/web-test-artifacts"
  TIMEOUT 900
  LABELS browser)

# The pages' labels, in node without a browser (seconds).
add_test(NAME web_labels_test
  COMMAND ${UAVRECON_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/labels.test.mjs
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(web_labels_test PROPERTIES TIMEOUT 60 LABELS web)
