# Tests of vf2::board_common: map file, importers (against the fixture files), cloud processing, keys and
# bundles, and the flash store under power cuts (simulated_disk.hpp).
file(GLOB VF2_BOARD_COMMON_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
vf2_add_catch_test(NAME vf2_board_common_tests SOURCES ${VF2_BOARD_COMMON_TEST_SOURCES} LIBS vf2::board_common)
target_compile_definitions(vf2_board_common_tests PRIVATE VF2_BOARD_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
