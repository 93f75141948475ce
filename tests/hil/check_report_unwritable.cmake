# cmake -DVF2HIL=prog -DNAME=scenario -DOUT=dir -P check_report_unwritable.cmake
# OUT/NAME/report.md is a link to /dev/full: opening it works, writing it does not (ENOSPC when the
# report is flushed on closing). `vf2hil run NAME --quick` must fail (exit 1) with that failure in
# summary.json (finish_scenario, hil/src/scenario_common.cpp) rather than pass on a lost report.
if(NOT EXISTS /dev/full)
  message(STATUS "no /dev/full: skipped")
  return()
endif()
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}/${NAME}")
file(CREATE_LINK /dev/full "${OUT}/${NAME}/report.md" SYMBOLIC)
execute_process(COMMAND ${VF2HIL} run ${NAME} --quick --out ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "expected exit 1 (the report could not be written), got ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
file(READ "${OUT}/${NAME}/summary.json" summary)
if(NOT summary MATCHES "report.md could not be written \\(closing it failed\\)")
  message(FATAL_ERROR "summary.json does not name the report failure:\n${summary}")
endif()
message(STATUS "${NAME}: the lost report is a failure")
