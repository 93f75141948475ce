# DENSO arm link: protocol conformance, DensoLink ↔ MockDenso in lockstep (memory pipe) and in real
# time over a pty (termios backend, mock in a thread), serial backends, port classification, config.
file(GLOB VF2_DENSO_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
find_package(Threads REQUIRED)
vf2_add_catch_test(NAME vf2_drivers_denso_tests SOURCES ${VF2_DENSO_TEST_SOURCES}
                   LIBS vf2::drivers_denso vf2::drivers_serial vf2::mocks vf2::config Threads::Threads util)
target_compile_definitions(vf2_drivers_denso_tests PRIVATE
                           VF2_DENSO_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
