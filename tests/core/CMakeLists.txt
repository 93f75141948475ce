# Unit and scenario tests of the pure core. Every test_*.cpp here joins one executable.
file(GLOB VF2_CORE_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
vf2_add_catch_test(NAME vf2_core_tests SOURCES ${VF2_CORE_TEST_SOURCES} LIBS vf2::core)
target_compile_definitions(vf2_core_tests PRIVATE VF2_CORE_DIR="${CMAKE_SOURCE_DIR}/core")
