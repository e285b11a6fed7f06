# gyrochain: design calculator for the analog signal chain of MEMS rate gyros.
cmake_minimum_required(VERSION 3.25)
project(gyrochain VERSION 0.1.0 LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(GYROCHAIN_TOP_LEVEL ON)
else()
  set(GYROCHAIN_TOP_LEVEL OFF)
endif()
option(GYROCHAIN_BUILD_TESTS "Build the gyrochain tests" ${GYROCHAIN_TOP_LEVEL})
option(GYROCHAIN_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(GYROCHAIN_BUILD_FUZZ "Build the libFuzzer harnesses (clang)" OFF)
# The core alone (no CLI, tests or install rules): the portable build that .ci/run makes with
# clang and with emscripten (scripts/build-core).
option(GYROCHAIN_CORE_ONLY "Build only the gyrochain::core library" OFF)
# The page (docs/web.md): core, presentation layer and the embind module, with emscripten
# (scripts/web); no CLI, tests or install rules.
option(GYROCHAIN_WEB "Build the browser page (emscripten) instead of the CLI" OFF)
# A folder holding only the header-only dependencies (eigen3/, boost/, nlohmann/, fmt/,
# dragonbox/): set by scripts/build-core for emscripten, which must not see all of /usr/include.
set(GYROCHAIN_DEPS_INCLUDE "" CACHE PATH "Header-only dependencies instead of find_package")
# Opt-in: a static, non-PIE CLI starts a few ms faster (fewer page faults of dynamic loading,
# docs/performance-notes.md). Sanitizer builds cannot link statically, so it turns itself off.
option(GYROCHAIN_STATIC_CLI "Link the gyrochain executable statically (non-PIE)" OFF)
# The Python module (src/python/, docs/python.md), when Debian's pybind11 is installed
# (scripts/bootstrap installs it); for the interpreter GYROCHAIN_PYTHON, Debian's by default.
option(GYROCHAIN_BUILD_PYTHON "Build the Python module (pybind11)" ON)
# A precompiled header for the unit tests, whose 63 files each parse Catch2's single header and
# most of them Eigen's (tests/CMakeLists.txt): parsed once instead (docs/performance-notes.md,
# "The test command's time"). Off by default under a compiler launcher: ccache caches no compile
# that uses a precompiled header unless its sloppiness settings allow it. Not for the core
# (loading the header costs about 1 s a file, more than most of its files parse) nor the CLI
# (GCC 12 then warns -Wstringop-overflow inside std::string in src/cli/report_sections.cpp).
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(gyrochain_pch_default OFF)
else()
  set(gyrochain_pch_default ON)
endif()
option(GYROCHAIN_PCH "Precompile the unit tests' common headers (Catch2, Eigen)" ${gyrochain_pch_default})
set(GYROCHAIN_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
if(GYROCHAIN_STATIC_CLI AND (CMAKE_CXX_FLAGS MATCHES "sanitize" OR CMAKE_EXE_LINKER_FLAGS MATCHES "sanitize"))
  message(STATUS "gyrochain: sanitizer flags set, linking the CLI dynamically")
  set(GYROCHAIN_STATIC_CLI OFF)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(GYROCHAIN_DEPS_INCLUDE)
  # The same libraries as imported header-only targets of one folder (fmt header-only).
  foreach(dep Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers fmt::fmt-header-only
          dragonbox::dragonbox)
    add_library(${dep} INTERFACE IMPORTED)
    target_include_directories(${dep} SYSTEM INTERFACE ${GYROCHAIN_DEPS_INCLUDE})
  endforeach()
  target_include_directories(Eigen3::Eigen SYSTEM INTERFACE ${GYROCHAIN_DEPS_INCLUDE}/eigen3)
  target_compile_definitions(fmt::fmt-header-only INTERFACE FMT_HEADER_ONLY=1)
  add_library(Threads::Threads INTERFACE IMPORTED)
else()
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(nlohmann_json 3.11 REQUIRED)
  find_package(Boost 1.74 REQUIRED)
  find_package(fmt REQUIRED)
  find_package(Threads REQUIRED)
  find_package(dragonbox REQUIRED)
endif()
if(NOT GYROCHAIN_CORE_ONLY AND NOT GYROCHAIN_WEB)
  find_package(CLI11 REQUIRED)
endif()
# Debian's libfmt-dev has no static archive: a static CLI uses fmt header-only, everywhere.
if(GYROCHAIN_STATIC_CLI OR GYROCHAIN_DEPS_INCLUDE)
  set(GYROCHAIN_FMT fmt::fmt-header-only)
else()
  set(GYROCHAIN_FMT fmt::fmt)
endif()

# Warnings live in a private interface target so consumers do not inherit them.
add_library(gyrochain_warnings INTERFACE)
target_compile_options(gyrochain_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion)
# GCC 12 at -O2 reports -Warray-bounds inside libstdc++'s std::map when nlohmann::json's
# constructors are inlined, and -Wrestrict inside std::string's operator+: both point into the
# standard library's headers, not at this code, and hid real warnings in the Release build's
# output. The sanitizer build (scripts/test --sanitize) checks bounds at run time.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(gyrochain_warnings INTERFACE -Wno-array-bounds -Wno-restrict)
endif()

# Not in a sanitizer build: the interpreter that loads the module has no sanitizer runtime.
if(GYROCHAIN_BUILD_PYTHON AND NOT GYROCHAIN_CORE_ONLY AND NOT GYROCHAIN_WEB AND EXISTS ${GYROCHAIN_PYTHON}
   AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  set(Python_EXECUTABLE ${GYROCHAIN_PYTHON})
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    message(STATUS "gyrochain: pybind11 not found (scripts/bootstrap installs it), no Python module")
  endif()
endif()

# src/export/: one file per `gyrochain export` format (include/gyrochain/export.hpp).
file(GLOB GYROCHAIN_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp
  ${PROJECT_SOURCE_DIR}/src/export/*.cpp)
add_library(gyrochain_core ${GYROCHAIN_CORE_SOURCES})
add_library(gyrochain::core ALIAS gyrochain_core)
# The version lives in project() above; the header is generated from it.
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/gyrochain/version.hpp @ONLY)
target_include_directories(gyrochain_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# The shipped default cores (designs/parts/cores/*.json; designs/README.md, "Topology") compiled
# into the library as string literals, so the CLI, the library's users and the page read the same
# data and need no installed path at run time. src/part_core.cpp includes the generated file.
set(cores_inc "// Generated by CMakeLists.txt from designs/parts/cores/*.json: edit those, not this.\n")
foreach(core cmid_pin internal_pole)
  set(core_file ${PROJECT_SOURCE_DIR}/designs/parts/cores/${core}.json)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${core_file})
  file(READ ${core_file} core_text)
  string(APPEND cores_inc "constexpr const char* default_core_${core} = R\"core_json(${core_text})core_json\";\n")
endforeach()
file(WRITE ${PROJECT_BINARY_DIR}/generated/default_cores.inc.new "${cores_inc}")
configure_file(${PROJECT_BINARY_DIR}/generated/default_cores.inc.new
  ${PROJECT_BINARY_DIR}/generated/default_cores.inc COPYONLY)  # rewritten only when it changes
target_include_directories(gyrochain_core PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(gyrochain_core PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json Boost::headers ${GYROCHAIN_FMT} dragonbox::dragonbox
  $<BUILD_INTERFACE:gyrochain_warnings>)  # the project's own warnings: not part of the installed package
include(GNUInstallDirs)
target_compile_definitions(gyrochain_core PRIVATE JSON_DIAGNOSTICS=1
  GYROCHAIN_BUILD_DATA_DIR="${PROJECT_SOURCE_DIR}/designs"
  GYROCHAIN_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/gyrochain/designs")
set_target_properties(gyrochain_core PROPERTIES OUTPUT_NAME gyrochain)
# No fused multiply-add contraction, even under -march=native: the simulation's random stream and
# its arithmetic are meant to give the same bits on every x86-64 machine (docs/simulation.md).
target_compile_options(gyrochain_core PRIVATE -ffp-contract=off)
# Boost 1.74's uBLAS (needed by Odeint's rosenbrock4) does not compile as C++20.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/simulate_odeint.cpp PROPERTIES COMPILE_OPTIONS -std=c++17)

if(GYROCHAIN_CORE_ONLY)
  return()
endif()

# The presentation layer: the JSON builders shared by the CLI's --json and the page (core and
# nlohmann only, no CLI11, no file I/O).
file(GLOB GYROCHAIN_PRESENT_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/present/*.cpp)
add_library(gyrochain_present STATIC ${GYROCHAIN_PRESENT_SOURCES})
target_include_directories(gyrochain_present PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_link_libraries(gyrochain_present PUBLIC gyrochain::core nlohmann_json::nlohmann_json
  PRIVATE ${GYROCHAIN_FMT} gyrochain_warnings)
target_compile_definitions(gyrochain_present PRIVATE JSON_DIAGNOSTICS=1)
# GCC 12 reports -Warray-bounds inside nlohmann's set_parents (JSON_DIAGNOSTICS) once these small
# builders inline it (as in src/cli/cmd_report.cpp): a false positive, off for this library.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(gyrochain_present PRIVATE -Wno-array-bounds)
endif()

if(GYROCHAIN_WEB)
  add_subdirectory(src/web)
  return()
endif()

file(GLOB GYROCHAIN_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(gyrochain ${GYROCHAIN_CLI_SOURCES})
target_link_libraries(gyrochain PRIVATE gyrochain_present gyrochain::core CLI11::CLI11 ${GYROCHAIN_FMT}
  nlohmann_json::nlohmann_json gyrochain_warnings)
target_compile_definitions(gyrochain PRIVATE JSON_DIAGNOSTICS=1)
if(GYROCHAIN_STATIC_CLI)
  target_link_options(gyrochain PRIVATE -static -no-pie)
  set_target_properties(gyrochain PROPERTIES POSITION_INDEPENDENT_CODE OFF)
endif()

if(pybind11_FOUND)
  add_subdirectory(src/python)
endif()

if(GYROCHAIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GYROCHAIN_BUILD_BENCH)
  add_subdirectory(tests/bench)
endif()
if(GYROCHAIN_BUILD_FUZZ)
  add_compile_definitions(GYROCHAIN_FUZZ_DESIGNS="${PROJECT_SOURCE_DIR}/designs")
  add_subdirectory(tests/fuzz)
endif()

# Installation: library, headers, CMake package (find_package(gyrochain) -> gyrochain::core),
# the CLI and the designs.
include(CMakePackageConfigHelpers)
set_target_properties(gyrochain_core PROPERTIES EXPORT_NAME core)
install(TARGETS gyrochain_core EXPORT gyrochainTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS gyrochain RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/gyrochain DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/gyrochain/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gyrochain)
install(DIRECTORY designs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gyrochain/designs)
install(EXPORT gyrochainTargets NAMESPACE gyrochain::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gyrochain)
configure_package_config_file(cmake/gyrochainConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/gyrochainConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gyrochain)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gyrochainConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gyrochainConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/gyrochainConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gyrochain)
