# Tests of rtos_port/ (vf2::rtos). Every test_*.cpp joins one executable. All of them carry the CTest
# labels `rtos` and `tsan` (the lock-free structures are meant to be run under the tsan preset):
#   cmake --preset tsan && cmake --build --preset tsan --target vf2_rtos_tests && ./build/tsan/tests/rtos/vf2_rtos_tests
#   ctest --preset default -L rtos
file(GLOB VF2_RTOS_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
vf2_add_catch_test(NAME vf2_rtos_tests SOURCES ${VF2_RTOS_TEST_SOURCES} LIBS vf2::rtos vf2_test_allocation_counter)
set_property(DIRECTORY APPEND PROPERTY LABELS rtos tsan)
