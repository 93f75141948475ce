# An integrator's project: links the installed core through find_package(vf2).
cmake_minimum_required(VERSION 3.25)
project(vf2_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(vf2 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vf2::core vf2::config)
