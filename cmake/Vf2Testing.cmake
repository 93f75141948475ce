# vf2_add_catch_test(NAME name SOURCES ... LIBS ...)
# One Catch2 (v2) executable; each TEST_CASE becomes its own CTest test through catch_discover_tests.
add_library(vf2_catch_main STATIC "${CMAKE_CURRENT_LIST_DIR}/catch_main.cpp")
target_link_libraries(vf2_catch_main PUBLIC Catch2::Catch2)
target_compile_definitions(vf2_catch_main PUBLIC VF2_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# One precompiled header (Catch2 + Eigen, ~3.3 s of parsing per TU otherwise) shared by every test executable
# (REUSE_FROM: the donor is compiled with the same flags as the tests; cmake/Vf2Pch.cmake says why;
# -Winvalid-pch, which CMake adds, turns any mismatch into a build error instead of a silent slow build).
if(VF2_PCH)
  # An executable, so that it is compiled -fPIE like the tests (a library's -fPIC makes the PCH unusable).
  add_executable(vf2_test_pch "${CMAKE_CURRENT_LIST_DIR}/test_pch.cpp")
  target_link_libraries(vf2_test_pch PRIVATE vf2_catch_main vf2::warnings Eigen3::Eigen)
  target_compile_options(vf2_test_pch PRIVATE ${VF2_PCH_WARNING_OPTIONS})
  target_precompile_headers(vf2_test_pch PRIVATE <catch2/catch.hpp> <Eigen/Dense> <Eigen/Geometry>
                            <array> <cmath> <string> <vector>)
endif()

# Every Catch2 executable, as one target: the sanitizer presets build it (`asan-ci`), so a new test executable
# is never left unbuilt there (catch_discover_tests would then register a failing <name>_NOT_BUILT test).
add_custom_target(vf2_catch_tests)

function(vf2_add_catch_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  add_dependencies(vf2_catch_tests ${T_NAME})
  target_link_libraries(${T_NAME} PRIVATE vf2_catch_main vf2::warnings ${T_LIBS})
  if(VF2_PCH)
    target_link_libraries(${T_NAME} PRIVATE Eigen3::Eigen)
    target_precompile_headers(${T_NAME} REUSE_FROM vf2_test_pch)
    target_compile_options(${T_NAME} PRIVATE ${VF2_PCH_WARNING_OPTIONS})
  endif()
  if(CMAKE_CROSSCOMPILING)
    # Target binaries cannot be listed on the build host: register the whole executable as one test.
    add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  else()
    # A test that cannot run here (e.g. no kernel CAN) WARNs "SKIPPED: <reason>" and CTest shows it as skipped.
    # -w NoTests: a CTest entry whose name matches no Catch2 test fails instead of passing silently.
    catch_discover_tests(${T_NAME} TEST_PREFIX "${T_NAME}: " EXTRA_ARGS -w NoTests
                         PROPERTIES TIMEOUT 600 SKIP_REGULAR_EXPRESSION "SKIPPED:"
                         WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  endif()
endfunction()

