# vf2::core — the pure, deterministic algorithms (no OS calls, no I/O, no allocation after init).
# Sources are globbed per folder so each area (model, field, haptic, safety, ...) can grow without
# touching this file; CONFIGURE_DEPENDS re-runs the glob when files are added.
file(GLOB_RECURSE VF2_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(vf2_core ${VF2_CORE_SOURCES})
add_library(vf2::core ALIAS vf2_core)
set_target_properties(vf2_core PROPERTIES EXPORT_NAME core OUTPUT_NAME vf2core)
target_include_directories(vf2_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vf2_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:vf2_warnings>)
# No exceptions or RTTI are needed by the core; Eigen must never assert-abort in release builds.
target_compile_definitions(vf2_core PUBLIC EIGEN_MPL2_ONLY)
install(TARGETS vf2_core EXPORT vf2Targets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(NOT VF2_CORE_ONLY)
  add_subdirectory(config)
endif()
