# The page's module in Node (tests/web/module_test.mjs): every shipped design through the module
# against this build's CLI. Registered when scripts/web has built build-web/gyrochain.js before
# CMake configured this tree (re-run cmake after the first scripts/web); scripts/web --test runs it
# too.
find_program(GYROCHAIN_NODE node)
if(GYROCHAIN_NODE AND EXISTS ${PROJECT_SOURCE_DIR}/build-web/gyrochain.js)
  add_test(NAME web.module COMMAND ${GYROCHAIN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web/module_test.mjs
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(web.module PROPERTIES ENVIRONMENT "GYROCHAIN_CLI=$<TARGET_FILE:gyrochain>" TIMEOUT 300)
endif()
