# CAN / CANopen / safety-I/O tests: codec, SafetyIoNode against MockSafetyNode (lockstep and
# socketpair), the SocketCAN backend (kernel tests skip themselves without AF_CAN), [safety_io] config.
file(GLOB VF2_DRIVERS_CAN_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
vf2_add_catch_test(NAME vf2_drivers_can_tests SOURCES ${VF2_DRIVERS_CAN_TEST_SOURCES}
                   LIBS vf2::drivers_estop_can vf2::mocks vf2::config)
target_compile_definitions(vf2_drivers_can_tests PRIVATE
  VF2_CAN_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
