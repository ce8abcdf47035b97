# Configures and builds a consumer project from scratch, runs its `controller` (under the
# toolchain's emulator when cross-compiled) and compares its output with the in-tree firmware
# example's (toolchains/firmware_example/expected_output.txt, which ctest holds equal to the
# firmware's output on every target): every line the consumer prints but `done` must be a
# line of it. The control: the same output with one fingerprint's last digit changed must be
# refused (that a build with FMA contraction prints other fingerprints on the Cortex-M4F is
# shown by the in-tree firmware example's contraction control, toolchains/CMakeLists.txt).
#   -DSOURCE=<project> -DBUILD=<dir> -DEXPECTED=<file> [-DPREFIX=<bmds prefix>]
#   [-DTOOLCHAIN=<file>] [-DPROGRAM=<path in the build>, default controller]
#   [-DBUILD_TARGET=<target>, default all] [-DEXTRA=a|b|...: more configure arguments]
cmake_minimum_required(VERSION 3.25)
set(_args -G Ninja)  # the build type: the consumer's default, as README's commands use it
if(PREFIX)
  list(APPEND _args -DCMAKE_PREFIX_PATH=${PREFIX})
endif()
if(EXTRA)
  string(REPLACE "|" ";" _extra "${EXTRA}")
  list(APPEND _args ${_extra})
endif()
set(_emulator)
if(TOOLCHAIN)
  include(${TOOLCHAIN})  # CMAKE_CXX_COMPILER and CMAKE_CROSSCOMPILING_EMULATOR
  find_program(_cxx ${CMAKE_CXX_COMPILER})
  if(NOT _cxx OR NOT CMAKE_CROSSCOMPILING_EMULATOR)
    message("SKIP: ${CMAKE_CXX_COMPILER} or the emulator of ${TOOLCHAIN} not found "
            "(scripts/setup installs them)")
    return()
  endif()
  set(_emulator ${CMAKE_CROSSCOMPILING_EMULATOR})
  list(APPEND _args -DCMAKE_TOOLCHAIN_FILE=${TOOLCHAIN})
endif()
if(NOT PROGRAM)
  set(PROGRAM controller)
endif()

file(REMOVE_RECURSE ${BUILD})

function(run_step what)
  execute_process(COMMAND ${ARGN} OUTPUT_VARIABLE _out ERROR_VARIABLE _out RESULT_VARIABLE _rc)
  if(NOT _rc STREQUAL "0")
    message(FATAL_ERROR "${what} failed (exit ${_rc}):\n${_out}")
  endif()
endfunction()
run_step("configure" ${CMAKE_COMMAND} -S ${SOURCE} -B ${BUILD}/build ${_args})
set(_target)
if(BUILD_TARGET)
  set(_target --target ${BUILD_TARGET})
endif()
run_step("build" ${CMAKE_COMMAND} --build ${BUILD}/build ${_target})
execute_process(COMMAND ${_emulator} ${BUILD}/build/${PROGRAM} OUTPUT_VARIABLE _out
                ERROR_VARIABLE _out RESULT_VARIABLE _rc TIMEOUT 120)
if(NOT _rc STREQUAL "0")
  message(FATAL_ERROR "${PROGRAM} exited with ${_rc}:\n${_out}")
endif()

file(STRINGS ${EXPECTED} _expected)
string(REGEX REPLACE "\n$" "" _printed "${_out}")
string(REPLACE "\n" ";" _lines "${_printed}")
list(POP_BACK _lines _last)
if(NOT _last STREQUAL "done" OR NOT _out MATCHES "fnv1a64=")
  message(FATAL_ERROR "${PROGRAM} printed no fingerprint or did not end with `done`:\n${_out}")
endif()

# The lines of `lines` that are not lines of the expected output.
function(lines_not_expected lines out_var)
  set(_missing)
  foreach(_line IN LISTS lines)
    list(FIND _expected "${_line}" _at)
    if(_at EQUAL -1)
      string(APPEND _missing "  ${_line}\n")
    endif()
  endforeach()
  set(${out_var} "${_missing}" PARENT_SCOPE)
endfunction()

lines_not_expected("${_lines}" _missing)
if(_missing)
  message(FATAL_ERROR "output differs from the in-tree firmware example (${EXPECTED}); not "
                      "there:\n${_missing}full output:\n${_out}")
endif()
string(REGEX MATCH "fnv1a64=[0-9a-f]+" _hash "${_printed}")
string(REGEX REPLACE "0$" "1" _changed "${_hash}")
if(_changed STREQUAL _hash)
  string(REGEX REPLACE ".$" "0" _changed "${_hash}")
endif()
string(REPLACE "${_hash}" "${_changed}" _control "${_lines}")
lines_not_expected("${_control}" _control_missing)
if(NOT _control_missing)
  message(FATAL_ERROR "control: with ${_hash} changed to ${_changed} the output still matched")
endif()
message("identical to the in-tree firmware example's lines (${EXPECTED}):\n${_out}"
        "control: ${_hash} changed in its last digit is refused")
