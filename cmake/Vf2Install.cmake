include(CMakePackageConfigHelpers)
install(EXPORT vf2Targets NAMESPACE vf2:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vf2 COMPONENT dev)
configure_package_config_file("${CMAKE_CURRENT_LIST_DIR}/vf2Config.cmake.in"
  "${CMAKE_CURRENT_BINARY_DIR}/vf2Config.cmake" INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vf2)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/vf2ConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/vf2Config.cmake" "${CMAKE_CURRENT_BINARY_DIR}/vf2ConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vf2 COMPONENT dev)
# The example configurations (the shipped config/ folder), with the programs.
install(DIRECTORY "${CMAKE_SOURCE_DIR}/config/" DESTINATION ${CMAKE_INSTALL_DATADIR}/vf2/config COMPONENT runtime)
