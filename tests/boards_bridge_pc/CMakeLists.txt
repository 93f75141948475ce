# Tests of vf2::boards_bridge_pc that need no hardware: what the site may run (signed bundle, map through
# its signed hash, the development override), the device check against devices that do not exist here
# (no /dev/ttyNOPE, no CAN kernel support, no Falcon), and the site telemetry writer on a simulated disk.
file(GLOB VF2_BRIDGE_PC_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
vf2_add_catch_test(NAME vf2_boards_bridge_pc_tests SOURCES ${VF2_BRIDGE_PC_TEST_SOURCES} LIBS vf2::boards_bridge_pc)
target_include_directories(vf2_boards_bridge_pc_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../board_common")
