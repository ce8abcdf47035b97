# The installed component `model`: a host program built on it reads a model file and evaluates
# it (K, d, f(target) = 0 in D); the control: asking for the component in a cross build must
# fail at configure time, saying why.
#   -DPREFIX=<bmds prefix> -DBUILD=<dir> -DMODEL=<model file> -DTOOLCHAIN=<cross toolchain>
cmake_minimum_required(VERSION 3.25)
set(_source ${CMAKE_CURRENT_LIST_DIR}/model_component)
file(REMOVE_RECURSE ${BUILD})
function(run_step what)
  execute_process(COMMAND ${ARGN} OUTPUT_VARIABLE _out ERROR_VARIABLE _out RESULT_VARIABLE _rc)
  if(NOT _rc STREQUAL "0")
    message(FATAL_ERROR "${what} failed (exit ${_rc}):\n${_out}")
  endif()
  set(_out "${_out}" PARENT_SCOPE)
endfunction()
run_step("configure" ${CMAKE_COMMAND} -S ${_source} -B ${BUILD}/host -G Ninja
         -DCMAKE_PREFIX_PATH=${PREFIX})
run_step("build" ${CMAKE_COMMAND} --build ${BUILD}/host)
run_step("read_model" ${BUILD}/host/read_model ${MODEL})
if(NOT _out STREQUAL "K = 8, d = 2, |f(target)| = 0, in D: 1\n")
  message(FATAL_ERROR "read_model printed: ${_out}")
endif()
message("host program on bmds::model: ${_out}")

execute_process(COMMAND ${CMAKE_COMMAND} -S ${_source} -B ${BUILD}/cross -G Ninja
                        -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_TOOLCHAIN_FILE=${TOOLCHAIN}
                OUTPUT_VARIABLE _out ERROR_VARIABLE _out RESULT_VARIABLE _rc)
if(_rc STREQUAL "0" OR NOT _out MATCHES "bmds::model is built for the build machine")
  message(FATAL_ERROR "control: the model component in a cross build was not refused "
                      "(exit ${_rc}):\n${_out}")
endif()
message("control: refused in the cross build, as it must be")
