# A tiny project built against an installed gyrochain (the install test).
cmake_minimum_required(VERSION 3.25)
project(gyrochain_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(gyrochain 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gyrochain::core)
