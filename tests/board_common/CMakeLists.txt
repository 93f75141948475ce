# Tests of vf2::board_common: map file, importers (against the fixture files), cloud processing, keys and
# bundles, and the flash store under power cuts (simulated_disk.hpp).
file(GLOB VF2_BOARD_COMMON_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
vf2_add_catch_test(NAME vf2_board_common_tests SOURCES ${VF2_BOARD_COMMON_TEST_SOURCES} LIBS vf2::board_common)
target_compile_definitions(vf2_board_common_tests PRIVATE VF2_BOARD_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

# The README's technician walkthrough with the real executables (when both tools are part of the build).
if(TARGET vf2ctl AND TARGET vf2map AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME "vf2_board_common_tests: technician walkthrough (vf2map, vf2ctl)"
           COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/walkthrough.sh" $<TARGET_FILE:vf2ctl> $<TARGET_FILE:vf2map>
                   "${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
endif()
