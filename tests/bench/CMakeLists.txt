# Google Benchmark programs (built with -DGYROCHAIN_BUILD_BENCH=ON, run by scripts/bench, not ctest).
find_package(benchmark REQUIRED)
file(GLOB GYROCHAIN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${GYROCHAIN_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE gyrochain::core benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE GYROCHAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
