cmake_minimum_required(VERSION 3.25)
project(vf2 VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "VF2 haptic teleoperation controller for a sandblasting robot")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# ccache as the compiler launcher when it is installed (never required): rebuilds of a clean clone,
# of the sanitizer presets and of the helpers' worktrees share one cache.
find_program(VF2_CCACHE ccache)
if(VF2_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${VF2_CCACHE}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(Vf2Warnings)
include(Vf2Helpers)
include(Vf2Pch)
include(Vf2Version)

# VF2_CORE_ONLY: build only core/ and its tests (used by the aarch64 cross build, where the
# device libraries are not installed for the target architecture).
option(VF2_CORE_ONLY "Build only the pure core and its tests" OFF)
option(VF2_BUILD_TESTS "Build the test suite" ON)
option(VF2_BUILD_BENCHMARKS "Build vf2bench" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

if(VF2_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  include(Vf2Testing)
endif()

# Repository-relative data (default configuration, fixtures) for tests and tools run from the build tree.
set(VF2_SOURCE_CONFIG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/config")

if(NOT VF2_CORE_ONLY)
  find_package(tomlplusplus REQUIRED)
  find_package(CLI11 REQUIRED)
  # The command-line tools' JSON documents (reports, diagnostics); header-only, never in a real-time path.
  find_package(nlohmann_json 3.11 REQUIRED)
endif()

# Install components (cmake/Vf2Package.cmake): the libraries, headers and CMake package are "dev"
# (package vf2-dev), the programs and what they need on site are "runtime" (package vf2).
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME dev)
add_subdirectory(core)
if(NOT VF2_CORE_ONLY)
  add_subdirectory(hal)
  add_subdirectory(drivers)
  add_subdirectory(rtos_port)
  add_subdirectory(boards)
  add_subdirectory(hil)
  set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME runtime)
  add_subdirectory(tools)
  set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME dev)
endif()
if(VF2_BUILD_TESTS)
  add_subdirectory(tests)
endif()

vf2_apply_precompiled_headers()
include(Vf2Install)
include(Vf2Package)
