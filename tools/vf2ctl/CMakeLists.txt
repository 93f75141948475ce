# vf2ctl — one executable; each cmd_*.cpp registers its sub-commands (command_registry.hpp).
file(GLOB VF2CTL_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(vf2ctl ${VF2CTL_SOURCES})
target_link_libraries(vf2ctl PRIVATE vf2::core vf2::config CLI11::CLI11 vf2_tools_common vf2_warnings)
foreach(lib vf2_hal vf2_rtos vf2_mocks vf2_drivers_falcon vf2_board_common vf2_drivers_serial vf2_drivers_estop_can vf2_boards_sim)
  if(TARGET ${lib})
    target_link_libraries(vf2ctl PRIVATE ${lib})
  endif()
endforeach()
target_compile_definitions(vf2ctl PRIVATE VF2_DEFAULT_CONFIG_DIR="${CMAKE_INSTALL_FULL_DATADIR}/vf2/config"
                                          VF2_SOURCE_CONFIG_DIR="${VF2_SOURCE_CONFIG_DIR}")
install(TARGETS vf2ctl)
target_link_libraries(vf2ctl PRIVATE vf2::version)  # --version
