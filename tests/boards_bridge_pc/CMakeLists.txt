# Tests of vf2::boards_bridge_pc that need no hardware: what the site may run (signed bundle, map through
# its signed hash, the development override), the device check against devices that do not exist here
# (no /dev/ttyNOPE, no CAN kernel support, no Falcon), and the site telemetry writer on a simulated disk;
# the device keeper and the overrun-burst stop under the real-time runner (the sim board's devices).
file(GLOB VF2_BRIDGE_PC_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
vf2_add_catch_test(NAME vf2_boards_bridge_pc_tests SOURCES ${VF2_BRIDGE_PC_TEST_SOURCES} LIBS vf2::boards_bridge_pc vf2::hil)
target_include_directories(vf2_boards_bridge_pc_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../board_common")

# The daemon's command line on this machine (no devices): refusals, --check naming each device.
if(TARGET vf2d AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME "vf2d bridge_pc: --config refused, --check names every missing device"
           COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/vf2d_site.sh" $<TARGET_FILE:vf2d> "${CMAKE_SOURCE_DIR}/config")
endif()

# `vf2hil plot` of a site recording: two bridge_pc-like sessions written through the site's rotating
# telemetry writer (one segment gzip-compressed afterwards), plotted per session and per telemetry folder.
find_package(ZLIB REQUIRED)
add_executable(vf2_site_recording site_recording.cpp)
target_link_libraries(vf2_site_recording PRIVATE vf2::hil ZLIB::ZLIB vf2_warnings)
if(TARGET vf2hil AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME "vf2hil plot: a site recording (sessions, rotated and compressed segments) gets the HIL plots"
           COMMAND ${CMAKE_COMMAND} -DRECORD=$<TARGET_FILE:vf2_site_recording> -DVF2HIL=$<TARGET_FILE:vf2hil>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/site-plot -P ${CMAKE_CURRENT_SOURCE_DIR}/check_site_plot.cmake)
endif()
if(TARGET vf2d AND TARGET vf2map AND TARGET vf2hil AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME "vf2d bridge_pc: a 3 s session names its build in the log, summary and segments, vf2hil plots it"
           COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/vf2d_session_plot.sh" $<TARGET_FILE:vf2d> $<TARGET_FILE:vf2map>
                   $<TARGET_FILE:vf2hil> "${CMAKE_SOURCE_DIR}/config")
endif()

# First motion (issue 19): the daemon as the packaged unit starts it (its ExecStart line, the bench's unsigned
# copy of config/bridge_pc.toml at the 10 % override) with every device a mock in another process; the operator's
# reset/teleop/stop through `vf2ctl session` (the viewer port's POST /api/request/<name>); motion, override, force
# and hold measured on the mocks' wires; the negative control without the dead-man. About 35 s.
if(TARGET vf2d AND TARGET vf2ctl AND TARGET vf2map AND TARGET vf2hil AND NOT CMAKE_CROSSCOMPILING)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME "vf2d bridge_pc: first motion at 10 % override with every device mocked across processes"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_first_motion.py $<TARGET_FILE:vf2d>
                   $<TARGET_FILE:vf2ctl> $<TARGET_FILE:vf2hil> $<TARGET_FILE:vf2map> "${CMAKE_SOURCE_DIR}/config"
                   ${CMAKE_CURRENT_BINARY_DIR}/first_motion --unit "${CMAKE_SOURCE_DIR}/boards/bridge_pc/systemd/vf2d.service")
  set_tests_properties("vf2d bridge_pc: first motion at 10 % override with every device mocked across processes"
                       PROPERTIES TIMEOUT 300)
endif()
