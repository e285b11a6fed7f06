# One test executable (Catch2), plus CLI tests that run the real binary through CTest.
find_package(Catch2 2.13 REQUIRED)
include(Catch)

file(GLOB GYROCHAIN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(gyrochain_tests ${GYROCHAIN_TEST_SOURCES})
target_link_libraries(gyrochain_tests PRIVATE gyrochain::core Catch2::Catch2WithMain
  nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(gyrochain_tests PRIVATE
  GYROCHAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GYROCHAIN_CLI="$<TARGET_FILE:gyrochain>"
  JSON_DIAGNOSTICS=1)
add_dependencies(gyrochain_tests gyrochain)
catch_discover_tests(gyrochain_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

include(${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.cmake)
