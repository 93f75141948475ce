# DENSO arm link: protocol conformance, DensoLink ↔ MockDenso in lockstep (memory pipe) and in real
# time over a pty (termios backend, mock in a thread), serial backends, port classification, config.
file(GLOB VF2_DENSO_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
find_package(Threads REQUIRED)
vf2_add_catch_test(NAME vf2_drivers_denso_tests SOURCES ${VF2_DENSO_TEST_SOURCES}
                   LIBS vf2::drivers_denso vf2::drivers_serial vf2::mocks vf2::config Threads::Threads util
                        vf2_test_allocation_counter)
target_compile_definitions(vf2_drivers_denso_tests PRIVATE
                           VF2_DENSO_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

# vf2ctl ports: exit codes and machine-readable output.
if(TARGET vf2ctl)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME "vf2ctl: ports --json is a JSON array of ports with ids and marks"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_ports_json.py $<TARGET_FILE:vf2ctl>)
  add_test(NAME "vf2ctl: ports lists a table and exits 0" COMMAND vf2ctl ports)
  set_tests_properties("vf2ctl: ports lists a table and exits 0" PROPERTIES
                       PASS_REGULAR_EXPRESSION "PORT +TRANSPORT +VID:PID|no serial ports found")
  add_test(NAME "vf2ctl: ports with an unknown option is a usage error (2)"
           COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:vf2ctl> "-DARGS=ports;--frobnicate" -DEXPECT=2
                   -P ${CMAKE_SOURCE_DIR}/tests/tools/expect_exit.cmake)
endif()
