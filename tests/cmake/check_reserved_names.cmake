# The committed list of reserved names covers this compiler: every name that
# codegen/reserved_names/find_reserved_names.sh finds for CXX in C++17 and GNU++17 is refused
# by the code generator (CHECKER prints the names it would accept). Variables: FIND, CXX,
# RUNTIME_INCLUDE, EIGEN_INCLUDE, CHECKER, WORK.
file(MAKE_DIRECTORY ${WORK})
foreach(_std c++17 gnu++17)
  execute_process(COMMAND ${FIND} ${RUNTIME_INCLUDE} ${EIGEN_INCLUDE} ${CXX} -std=${_std}
                  OUTPUT_FILE ${WORK}/found_${_std}.txt RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "find_reserved_names.sh failed for -std=${_std}: ${err}")
  endif()
  execute_process(COMMAND ${CHECKER} ${WORK}/found_${_std}.txt RESULT_VARIABLE rc
                  OUTPUT_VARIABLE accepted)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "codegen accepts names that collide with -std=${_std}'s headers "
                        "(run scripts/update_reserved_names):\n${accepted}")
  endif()
endforeach()
