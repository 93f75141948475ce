# vf2bench's report machinery (JSON writer, percentiles, targets) and its command-line errors. The
# benchmark runs themselves are checked by the vf2bench_all_quick CTest in tools/vf2bench/.
if(NOT TARGET vf2bench)
  return()
endif()
set(VF2BENCH_DIR ${CMAKE_SOURCE_DIR}/tools/vf2bench)
vf2_add_catch_test(NAME vf2_bench_report_tests
                   SOURCES test_bench_report.cpp ${VF2BENCH_DIR}/bench_json.cpp ${VF2BENCH_DIR}/bench_stats.cpp)
target_include_directories(vf2_bench_report_tests PRIVATE ${VF2BENCH_DIR})

set(VF2BENCH $<TARGET_FILE:vf2bench>)
set(EXPECT_EXIT ${CMAKE_SOURCE_DIR}/tests/tools/expect_exit.cmake)
# "label|arguments separated by spaces"
foreach(case
    "all with an unknown option|all --bogus"
    "all --only with a name outside the suite|all --only frobnicate"
    "all --json without a file|all --json"
    "link --poll-us below 20 us|link --poll-us 5"
    "link --priority above 99|link --priority 100"
    "mapload --sizes 0|mapload --sizes 0"
    "mapload --repeats 0|mapload --repeats 0"
    "step --sizes with a bad entry|step --sizes 10,x")
  string(FIND "${case}" "|" bar)
  string(SUBSTRING "${case}" 0 ${bar} label)
  math(EXPR from "${bar} + 1")
  string(SUBSTRING "${case}" ${from} -1 args)
  string(REPLACE " " ";" args "${args}")
  add_test(NAME "vf2bench: ${label} is a usage error (2)"
           COMMAND ${CMAKE_COMMAND} -DCMD=${VF2BENCH} "-DARGS=${args}" -DEXPECT=2 -P ${EXPECT_EXIT})
endforeach()
add_test(NAME "vf2bench: all --help exits 0" COMMAND vf2bench all --help)
set_tests_properties("vf2bench: all --help exits 0" PROPERTIES PASS_REGULAR_EXPRESSION "--quick")

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME "vf2bench: link lockstep cycles equal wire + response time (hand-worked limits)"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_link_lockstep.py ${VF2BENCH})
add_test(NAME "vf2bench: mapload bookkeeping on 2,000 points (formats, file sizes, every point in the grid)"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_mapload_small.py ${VF2BENCH})
