# vf2hil — the hardware-in-the-loop runner: the command line over hil/ (scenarios, campaigns), reports and plots.
# Each cmd_*.cpp adds sub-commands through hil_commands.hpp.
file(GLOB VF2HIL_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(vf2hil ${VF2HIL_SOURCES})
target_link_libraries(vf2hil PRIVATE vf2::hil vf2_drivers_serial vf2::viewer CLI11::CLI11 vf2_tools_common vf2_warnings)
target_compile_definitions(vf2hil PRIVATE VF2HIL_PLOT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots"
                                          VF2HIL_INSTALLED_PLOT_DIR="${CMAKE_INSTALL_FULL_DATADIR}/vf2/plots")
install(TARGETS vf2hil)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/plots")
  install(DIRECTORY plots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vf2/plots)
endif()
# The mutation test (`vf2hil mutants` runs it): its own build of the safety sources, never installed.
add_subdirectory(mutants)
add_dependencies(vf2hil vf2hil_mutants)
target_compile_definitions(vf2hil PRIVATE VF2HIL_MUTANTS_BIN="$<TARGET_FILE:vf2hil_mutants>")
find_package(ZLIB REQUIRED)  # `vf2hil plot`: site telemetry segments compressed after the fact (.csv.gz)
target_link_libraries(vf2hil PRIVATE ZLIB::ZLIB)
