# Runs `bmds codegen` as a user would and checks its contract. Variables:
#   BMDS, MODEL, OUT, NAME, SCALAR, EXTRA (a ;-list), and either GOLDEN (success expected, the
#   output must equal GOLDEN byte for byte) or EXPECT_ERROR (exit code 2, stderr must match this
#   regex, and no output file may exist).
get_filename_component(_dir ${OUT} DIRECTORY)
file(MAKE_DIRECTORY ${_dir})
file(REMOVE ${OUT})
execute_process(
  COMMAND ${BMDS} codegen ${MODEL} -o ${OUT} --name ${NAME} --scalar ${SCALAR} ${EXTRA}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(DEFINED GOLDEN)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "bmds codegen failed (${rc}): ${err}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT} ${GOLDEN} RESULT_VARIABLE diff)
  if(NOT diff EQUAL 0)
    message(FATAL_ERROR "${OUT} differs from ${GOLDEN}")
  endif()
else()
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "expected exit code 2, got ${rc}: ${err}")
  endif()
  if(NOT err MATCHES "${EXPECT_ERROR}")
    message(FATAL_ERROR "stderr does not match '${EXPECT_ERROR}': ${err}")
  endif()
  if(EXISTS ${OUT})
    message(FATAL_ERROR "a refused model left an output file ${OUT}")
  endif()
endif()
