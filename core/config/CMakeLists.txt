# vf2::config — init-time configuration reading: TOML text → the core's plain parameter structs.
# It never touches the hot path; file I/O stays with the callers (tools, boards).
file(GLOB VF2_CONFIG_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(vf2_config ${VF2_CONFIG_SOURCES})
add_library(vf2::config ALIAS vf2_config)
set_target_properties(vf2_config PROPERTIES EXPORT_NAME config OUTPUT_NAME vf2config)
target_include_directories(vf2_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vf2_config PUBLIC vf2_core tomlplusplus::tomlplusplus PRIVATE $<BUILD_INTERFACE:vf2_warnings>)
install(TARGETS vf2_config EXPORT vf2Targets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
