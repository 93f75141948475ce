# Falcon: codecs, kinematics, transport, firmware loader, homing, lost device, faults, config.
file(GLOB VF2_FALCON_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
vf2_add_catch_test(NAME vf2_drivers_falcon_tests SOURCES ${VF2_FALCON_TEST_SOURCES}
                   LIBS vf2::drivers_falcon vf2::mocks vf2::config vf2_test_allocation_counter vf2_test_support)
target_compile_definitions(vf2_drivers_falcon_tests PRIVATE
  VF2_FALCON_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
