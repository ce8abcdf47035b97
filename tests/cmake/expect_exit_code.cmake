# Runs a program and passes only when it exits with exactly EXPECTED_CODE (ctest's WILL_FAIL
# would accept any non-zero status, a usage error included). Variables: PROGRAM, ARGS (a
# |-separated list), EXPECTED_CODE.
cmake_minimum_required(VERSION 3.25)
string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND ${PROGRAM} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
message("${out}${err}")
if(NOT "${rc}" STREQUAL "${EXPECTED_CODE}")
  message(FATAL_ERROR "exit code ${rc}, expected ${EXPECTED_CODE}")
endif()
