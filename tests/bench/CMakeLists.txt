# vf2bench's report machinery (JSON writer, percentiles, targets) and its command-line errors. The
# benchmark runs themselves are checked by the vf2bench_all_quick CTest in tools/vf2bench/.
if(NOT TARGET vf2bench)
  return()
endif()
set(VF2BENCH_DIR ${CMAKE_SOURCE_DIR}/tools/vf2bench)
vf2_add_catch_test(NAME vf2_bench_report_tests
                   SOURCES test_bench_report.cpp ${VF2BENCH_DIR}/bench_stats.cpp
                   LIBS vf2_tools_common)
target_include_directories(vf2_bench_report_tests PRIVATE ${VF2BENCH_DIR})

set(VF2BENCH $<TARGET_FILE:vf2bench>)
set(EXPECT_EXIT ${CMAKE_SOURCE_DIR}/tests/tools/expect_exit.cmake)
# "label|arguments separated by spaces|what the error must say (a regex: the option's name and why)"
foreach(case
    "all with an unknown option|all --bogus|not expected: --bogus"
    "all --only with a name outside the suite|all --only frobnicate|--only: frobnicate not in"
    "all --json without a file|all --json|--json: 1 required FILE missing"
    "link --poll-us below 20 us|link --poll-us 5|--poll-us: '5' is not a whole number in 20..100000"
    "link --poll-us negative|link --poll-us -1|--poll-us: '-1' is not a whole number in 20..100000"
    "link --priority above 99|link --priority 100|--priority: '100' is not a whole number in 0..99"
    "link --priority with a fraction|link --priority 1.5|--priority: '1.5' is not a whole number"
    "mapload --sizes 0|mapload --sizes 0|--sizes: '0' is not a whole number in 1..100000000"
    "mapload --sizes above 100 M|mapload --sizes 1000,200000000|--sizes: '200000000' is not a whole number"
    "mapload --repeats 0|mapload --repeats 0|--repeats: '0' is not a whole number in 1..1000"
    "step --sizes with a bad entry|step --sizes 10,x|--sizes: 'x' is not a whole number"
    "step --sizes negative|step --sizes -5|--sizes: '-5' is not a whole number"
    "step with an unknown option|step --frobnicate|not expected: --frobnicate"
    "step --poses 0|step --poses 0|--poses: '0' is not a whole number in 1..10000000"
    "loop --seconds with a fraction|loop --seconds 1.5|--seconds: '1.5' is not a whole number in 1..86400"
    "loop --phase above 999 us|loop --phase 1000|--phase: '1000' is not a whole number in 0..999"
    "loop slices shorter than 1 s|loop --seconds 2 --rounds 3|--seconds / --rounds must be at least 1 s per slice"
    "kin with a flag Google Benchmark does not know|kin --benchmark_frobnicate|unrecognized command-line flag: --benchmark_frobnicate")
  string(REPLACE "|" ";" fields "${case}")
  list(GET fields 0 label)
  list(GET fields 1 args)
  list(GET fields 2 match)
  string(REPLACE " " ";" args "${args}")
  add_test(NAME "vf2bench: ${label} is a usage error (2)"
           COMMAND ${CMAKE_COMMAND} -DCMD=${VF2BENCH} "-DARGS=${args}" -DEXPECT=2 "-DMATCH=${match}" -P ${EXPECT_EXIT})
endforeach()
# --help of every sub-command exits 0 and lists its options (CLI11's help, from the same option table
# the parser uses).
foreach(case "all|--only" "step|--sizes" "link|--poll-us" "mapload|--repeats" "loop|--no-cyclictest"
             "kin|Google Benchmark")
  string(REPLACE "|" ";" fields "${case}")
  list(GET fields 0 cmd)
  list(GET fields 1 match)
  add_test(NAME "vf2bench: ${cmd} --help exits 0" COMMAND vf2bench ${cmd} --help)
  set_tests_properties("vf2bench: ${cmd} --help exits 0" PROPERTIES PASS_REGULAR_EXPRESSION "${match}")
endforeach()
add_test(NAME "vf2bench: no command is a usage error (2)"
         COMMAND ${CMAKE_COMMAND} -DCMD=${VF2BENCH} "-DARGS=" -DEXPECT=2 -P ${EXPECT_EXIT})
add_test(NAME "vf2bench: an unknown command is a usage error (2)"
         COMMAND ${CMAKE_COMMAND} -DCMD=${VF2BENCH} "-DARGS=frobnicate" -DEXPECT=2 "-DMATCH=unknown command 'frobnicate'"
                 -P ${EXPECT_EXIT})

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME "vf2bench: link lockstep cycles equal wire + response time (hand-worked limits)"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_link_lockstep.py ${VF2BENCH})
add_test(NAME "vf2bench: mapload bookkeeping on 2,000 points (formats, file sizes, every point in the grid)"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_mapload_small.py ${VF2BENCH})
add_test(NAME "vf2bench: the README results check fails on a changed figure, a mismatch, an allocation, work above the bound"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_render_step_results.py
                 ${VF2BENCH_DIR}/render_step_results.py ${VF2BENCH_DIR}/results/step.json)
add_test(NAME "vf2bench: loop --json is one document of the documented shape (1 s, no cyclictest)"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_loop_json.py ${VF2BENCH})
add_test(NAME "vf2bench: kin passes the other arguments to Google Benchmark (format, filter)"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_kin_passthrough.py ${VF2BENCH})
