# vf2bench — speed and memory are measured here (Google Benchmark and custom latency runs), never
# asserted by timed unit tests. Each bench_*.cpp registers one sub-command (see bench_registry.hpp).
find_package(benchmark REQUIRED)
file(GLOB VF2BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(vf2bench ${VF2BENCH_SOURCES})
target_link_libraries(vf2bench PRIVATE vf2::core vf2_tools_common vf2_warnings benchmark::benchmark)
foreach(lib vf2_config vf2_hal vf2_mocks vf2_rtos vf2_boards_sim vf2_hil vf2_board_common vf2_drivers_denso vf2_drivers_serial)
  if(TARGET ${lib})
    target_link_libraries(vf2bench PRIVATE ${lib})
  endif()
endforeach()
# The kd-tree baseline of `vf2bench step` (nanoflann stays out of core/).
# The operator view (tools/viewer, defined after this folder: linked by name).
target_link_libraries(vf2bench PRIVATE vf2_viewer)
find_package(nanoflann REQUIRED)
target_link_libraries(vf2bench PRIVATE nanoflann::nanoflann)
install(TARGETS vf2bench)

# CI: the whole suite at its quick size into one JSON document; the check is that the document parses
# and has every section with results and targets — never a timing (the machine is shared).
if(VF2_BUILD_TESTS)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME vf2bench_all_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_all_json.py $<TARGET_FILE:vf2bench>
                   ${CMAKE_BINARY_DIR}/bench-quick.json)
  # Alone: the loop and real-time link parts measure scheduling, other tests running beside them would
  # only make the numbers worse (never the result: no timing is checked).
  set_tests_properties(vf2bench_all_quick PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE LABELS bench)
  # The figures of core/README-field.md are rendered from the committed results file (never typed): the
  # block must equal a fresh rendering, and the file must be consistent (0 mismatches, 0 allocations, no
  # work above the bound). No timing is checked.
  add_test(NAME vf2bench_step_results_in_readme
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/render_step_results.py --check
                   ${CMAKE_CURRENT_SOURCE_DIR}/results/step.json ${CMAKE_SOURCE_DIR}/core/README-field.md)
endif()
