# Runs `bmds codegen --name NAME` for every name of NAMES and compiles one translation unit
# that includes every standard header and then every header that was generated, in C++17 and
# GNU++17: a name is either refused with a clear message or compiles. GOOD names must be
# accepted (so that the compile checks something). Variables: BMDS, MODEL, CXX, RUNTIME_INCLUDE,
# EIGEN_INCLUDE, HEADERS (standard_headers.txt), WORK, NAMES and GOOD (;-lists).
cmake_policy(SET CMP0057 NEW)  # if(... IN_LIST ...)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(STRINGS ${HEADERS} _lines REGEX "^[a-z]")
set(_tu "")
foreach(_line IN LISTS _lines)
  string(REPLACE " " ";" _line "${_line}")
  foreach(_h IN LISTS _line)
    string(APPEND _tu "#include <${_h}>\n")
  endforeach()
endforeach()
set(_accepted "")
foreach(_name IN LISTS NAMES GOOD)
  execute_process(COMMAND ${BMDS} codegen ${MODEL} -o ${WORK}/${_name}.hpp --name ${_name}
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
  if(rc EQUAL 0)
    list(APPEND _accepted ${_name})
    string(APPEND _tu "#include \"${_name}.hpp\"\n")
  elseif(NOT rc EQUAL 2 OR NOT err MATCHES "'${_name}' cannot name the model's namespace: ")
    message(FATAL_ERROR "--name ${_name}: exit ${rc} without a clear refusal: ${err}")
  endif()
endforeach()
foreach(_name IN LISTS GOOD)
  if(NOT _name IN_LIST _accepted)
    message(FATAL_ERROR "--name ${_name} was refused: the compile below would prove nothing")
  endif()
endforeach()
file(WRITE ${WORK}/all_names.cpp "${_tu}")
foreach(_std c++17 gnu++17)
  execute_process(COMMAND ${CXX} -std=${_std} -fsyntax-only -I${WORK} -I${RUNTIME_INCLUDE}
                          -isystem ${EIGEN_INCLUDE} ${WORK}/all_names.cpp
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(SUBSTRING "${err}" 0 3000 err)
    message(FATAL_ERROR "-std=${_std}: the generated headers (${_accepted}) do not compile:\n${err}")
  endif()
endforeach()
list(LENGTH _accepted _n)
message("${_n} names accepted and compiled in C++17 and GNU++17: ${_accepted}")
