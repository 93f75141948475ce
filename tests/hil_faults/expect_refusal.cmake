# cmake -DCMD=prog -DARGS="a;b" -DEXPECT=N -DMATCH=regex -DNO_PATH=dir -P expect_refusal.cmake
# Passes when prog exits with N, its stdout+stderr match the regex, and NO_PATH does not exist afterwards
# (a refused configuration must not build a world: no output directory, no telemetry).
file(REMOVE_RECURSE "${NO_PATH}")
execute_process(COMMAND ${CMD} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL EXPECT)
  message(FATAL_ERROR "expected exit ${EXPECT}, got ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT "${out}${err}" MATCHES "${MATCH}")
  message(FATAL_ERROR "output does not match '${MATCH}'\nstdout: ${out}\nstderr: ${err}")
endif()
if(EXISTS "${NO_PATH}")
  message(FATAL_ERROR "${NO_PATH} exists: the refused configuration built a world")
endif()
message(STATUS "refused with exit ${rc} as expected")
