# vf2::version — what a binary says it is (`vf2d --version`, `vf2ctl --version`, the site's summary.json):
# the project version, the short commit and the build type. The commit is read at BUILD time by a script
# that rewrites build_info.cpp only when it changed, so a rebuild after a commit names the new one and an
# unchanged tree recompiles nothing. Outside a git checkout (a source tarball) the commit is "unknown".
set(VF2_VERSION_CPP "${CMAKE_BINARY_DIR}/generated/vf2_build_info.cpp")
add_custom_target(vf2_build_info_gen
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${VF2_VERSION_CPP}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=$<CONFIG>
          -P ${CMAKE_CURRENT_LIST_DIR}/version/write_build_info.cmake
  BYPRODUCTS ${VF2_VERSION_CPP}
  COMMENT "vf2 build info (version, commit)" VERBATIM)
add_library(vf2_version STATIC ${VF2_VERSION_CPP})
add_dependencies(vf2_version vf2_build_info_gen)
target_include_directories(vf2_version PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_LIST_DIR}/version/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_library(vf2::version ALIAS vf2_version)
set_target_properties(vf2_version PROPERTIES EXPORT_NAME version)
install(TARGETS vf2_version EXPORT vf2Targets COMPONENT dev)
install(DIRECTORY ${CMAKE_CURRENT_LIST_DIR}/version/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
