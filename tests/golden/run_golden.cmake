# One golden test: runs the CLI writing ACTUAL, then compares it with EXPECTED within RTOL/ATOL (csv_diff).
# With the environment variable GYRO_UPDATE_GOLDEN=1 the answer file is rewritten instead (review the diff!).
#   cmake -DCLI=... -DDIFF=... -DEXPECTED=... -DACTUAL=... -DRTOL=... -DATOL=... [-DCOLUMN_ATOL="c=tol;..."]
#         -DARGS="a;b;..." -P run_golden.cmake
execute_process(COMMAND ${CLI} ${ARGS} --out ${ACTUAL} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gyro ${ARGS} failed (${rc}):\n${out}\n${err}")
endif()
if("$ENV{GYRO_UPDATE_GOLDEN}" STREQUAL "1")
  file(COPY_FILE ${ACTUAL} ${EXPECTED})
  message(STATUS "rewrote ${EXPECTED}")
  return()
endif()
execute_process(COMMAND ${DIFF} ${EXPECTED} ${ACTUAL} ${RTOL} ${ATOL} ${COLUMN_ATOL} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${ACTUAL} differs from ${EXPECTED}")
endif()
