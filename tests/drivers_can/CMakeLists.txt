# CAN / CANopen / safety-I/O tests: codec, SafetyIoNode against MockSafetyNode (lockstep and
# socketpair), the SocketCAN backend (kernel tests skip themselves without AF_CAN), [safety_io] config.
file(GLOB VF2_DRIVERS_CAN_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
vf2_add_catch_test(NAME vf2_drivers_can_tests SOURCES ${VF2_DRIVERS_CAN_TEST_SOURCES}
                   LIBS vf2::drivers_estop_can vf2::mocks vf2::config vf2_test_allocation_counter)
target_compile_definitions(vf2_drivers_can_tests PRIVATE
  VF2_CAN_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

# The kernel SocketCAN tests once more as one CTest entry that CTest reports as "Skipped" (not
# "Passed") when they WARN "SKIPPED: ..." because this kernel has no AF_CAN or no vcan interface.
add_test(NAME vf2_drivers_can_tests_kernel_can COMMAND vf2_drivers_can_tests "[kernel-can]")
set_tests_properties(vf2_drivers_can_tests_kernel_can PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:" TIMEOUT 60)
