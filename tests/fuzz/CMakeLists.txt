# libFuzzer targets (tests/fuzz/README.md). Built only with clang and -DVF2_FUZZ=ON: the normal g++
# build ignores this folder. Each target's entry logic lives in include/vf2/fuzz/<target>.hpp, shared with
# the g++ regression test in tests/fuzz_regressions/ so that the regressions run exactly the fuzzed code.
option(VF2_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(NOT VF2_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "VF2_FUZZ=ON needs clang++ (libFuzzer); the fuzz targets are skipped with ${CMAKE_CXX_COMPILER_ID}")
  return()
endif()

# The code under test is compiled HERE, into the fuzz targets, from its own source files, with the fuzzer's
# coverage instrumentation and the sanitizers (-fsanitize=fuzzer-no-link for the objects, fuzzer for the
# entry and the link): full edge coverage of the parsers without instrumenting — or even building — the
# rest of the tree. Only the translation units a target needs are listed; a missing one is a link error.
set(VF2_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
set(R "${CMAKE_SOURCE_DIR}")

# vf2_fuzz_objects(NAME n SOURCES ... LIBS ...): the instrumented objects of part of the tree, as a static
# library so that a target links only the objects it uses.
function(vf2_fuzz_objects)
  cmake_parse_arguments(O "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_library(${O_NAME} STATIC ${O_SOURCES})
  target_compile_options(${O_NAME} PRIVATE ${VF2_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
  target_include_directories(${O_NAME} PUBLIC
    "${R}/core/include" "${R}/core/config/include" "${R}/hal/include" "${R}/hal/mocks/include"
    "${R}/drivers/estop_can/include" "${R}/boards/common/include")
  target_link_libraries(${O_NAME} PUBLIC Eigen3::Eigen ${O_LIBS} PRIVATE vf2::warnings)
endfunction()

find_package(PkgConfig REQUIRED)
pkg_check_modules(VF2_FUZZ_SODIUM REQUIRED IMPORTED_TARGET libsodium)

vf2_fuzz_objects(NAME vf2_fuzz_core SOURCES "${R}/core/src/robot_model.cpp" "${R}/core/src/field/field_params.cpp"
  "${R}/core/src/kinematics.cpp" "${R}/core/src/field/capsule_length.cpp"
  "${R}/core/src/haptic/force_limits.cpp" "${R}/core/src/haptic/operator_model.cpp"
  "${R}/core/src/haptic/human_factors.cpp")
vf2_fuzz_objects(NAME vf2_fuzz_hal SOURCES
  "${R}/hal/src/line_protocol.cpp" "${R}/hal/src/falcon_protocol.cpp" "${R}/hal/src/canopen.cpp"
  "${R}/hal/src/can_frame.cpp" "${R}/hal/src/safety_io.cpp" LIBS vf2_fuzz_core)
vf2_fuzz_objects(NAME vf2_fuzz_can SOURCES
  "${R}/hal/mocks/src/memory_can_bus.cpp" "${R}/drivers/estop_can/src/safety_io_node.cpp"
  "${R}/drivers/estop_can/src/fd_can_io.cpp" "${R}/drivers/estop_can/src/linux_can_frame.cpp"
  LIBS vf2_fuzz_hal vf2_fuzz_config)
file(GLOB vf2_fuzz_config_sources CONFIGURE_DEPENDS "${R}/core/config/src/*.cpp")
vf2_fuzz_objects(NAME vf2_fuzz_config SOURCES ${vf2_fuzz_config_sources} LIBS vf2_fuzz_core tomlplusplus::tomlplusplus)
file(GLOB vf2_fuzz_board_sources CONFIGURE_DEPENDS "${R}/boards/common/src/*.cpp")
# The site's telemetry segments stand on rtos_port's recorder, which no fuzz target parses: left out, so the
# instrumented objects stay the parsers' and boards/common's own.
list(FILTER vf2_fuzz_board_sources EXCLUDE REGEX "/telemetry_files\\.cpp$")
vf2_fuzz_objects(NAME vf2_fuzz_board SOURCES ${vf2_fuzz_board_sources}
                 LIBS vf2_fuzz_config tomlplusplus::tomlplusplus PkgConfig::VF2_FUZZ_SODIUM)

# vf2_add_fuzzer(NAME target OBJECTS ...): executable fuzz_<target> from fuzz_<target>.cpp.
function(vf2_add_fuzzer)
  cmake_parse_arguments(F "" "NAME" "OBJECTS" ${ARGN})
  add_executable(fuzz_${F_NAME} "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${F_NAME}.cpp")
  target_include_directories(fuzz_${F_NAME} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/include")
  target_compile_options(fuzz_${F_NAME} PRIVATE ${VF2_FUZZ_FLAGS} -fsanitize=fuzzer)
  target_link_options(fuzz_${F_NAME} PRIVATE ${VF2_FUZZ_FLAGS} -fsanitize=fuzzer)
  target_link_libraries(fuzz_${F_NAME} PRIVATE vf2::warnings ${F_OBJECTS})
  set_property(GLOBAL APPEND PROPERTY VF2_FUZZ_TARGETS fuzz_${F_NAME})
endfunction()

vf2_add_fuzzer(NAME line_protocol OBJECTS vf2_fuzz_hal vf2_fuzz_core)
vf2_add_fuzzer(NAME falcon_protocol OBJECTS vf2_fuzz_hal vf2_fuzz_core)
vf2_add_fuzzer(NAME canopen OBJECTS vf2_fuzz_can vf2_fuzz_hal vf2_fuzz_config vf2_fuzz_core)
vf2_add_fuzzer(NAME config OBJECTS vf2_fuzz_config vf2_fuzz_core)
vf2_add_fuzzer(NAME point_import OBJECTS vf2_fuzz_board vf2_fuzz_config vf2_fuzz_core)
vf2_add_fuzzer(NAME map_file OBJECTS vf2_fuzz_board vf2_fuzz_config vf2_fuzz_core)
vf2_add_fuzzer(NAME flash_store OBJECTS vf2_fuzz_board vf2_fuzz_config vf2_fuzz_core)

# `cmake --build <dir> --target vf2_fuzzers` builds all of them (and nothing else of the tree).
get_property(vf2_fuzz_targets GLOBAL PROPERTY VF2_FUZZ_TARGETS)
add_custom_target(vf2_fuzzers DEPENDS ${vf2_fuzz_targets})

# The regression replay (tests/fuzz_regressions) built a second time here, against the same instrumented
# objects and under ASan+UBSan, so that a replay also catches what only a sanitizer sees.
if(VF2_BUILD_TESTS)
  vf2_add_catch_test(NAME vf2_fuzz_regressions_asan_tests
                     SOURCES "${CMAKE_SOURCE_DIR}/tests/fuzz_regressions/test_fuzz_regressions.cpp"
                             "${CMAKE_SOURCE_DIR}/tests/fuzz_regressions/test_toml_depth.cpp"
                     LIBS vf2_fuzz_can vf2_fuzz_board vf2_fuzz_hal vf2_fuzz_config vf2_fuzz_core)
  target_include_directories(vf2_fuzz_regressions_asan_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/include")
  target_compile_definitions(vf2_fuzz_regressions_asan_tests PRIVATE VF2_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_options(vf2_fuzz_regressions_asan_tests PRIVATE ${VF2_FUZZ_FLAGS})
  target_link_options(vf2_fuzz_regressions_asan_tests PRIVATE ${VF2_FUZZ_FLAGS})
endif()
