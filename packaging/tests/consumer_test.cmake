# Configures and builds a consumer project from scratch, runs its `controller` (under the
# toolchain's emulator when cross-compiled) and compares its output with the in-tree firmware
# example's (toolchains/firmware_example/expected_output.txt, which ctest holds equal to the
# firmware's output on every target): every line the consumer prints but `done` must be a
# line of it.
#   -DSOURCE=<project> -DBUILD=<dir> -DEXPECTED=<file> [-DPREFIX=<bmds prefix>]
#   [-DTOOLCHAIN=<file>] [-DPROGRAM=<path in the build>, default controller]
#   [-DBUILD_TARGET=<target>, default all] [-DEXTRA=a|b|...: more configure arguments]
#   [-DCONTROL_WITHOUT_DETERMINISTIC=ON: build a copy of SOURCE without bmds::deterministic;
#    its output must then differ (with FMA on the target): the comparison sees one ulp]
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
if(CONTROL_WITHOUT_DETERMINISTIC)
  file(COPY ${SOURCE}/ DESTINATION ${BUILD}/source)
  file(READ ${BUILD}/source/CMakeLists.txt _text)
  string(REPLACE "PRIVATE arm bmds::deterministic)" "PRIVATE arm)" _control "${_text}")
  if(_control STREQUAL _text)
    message(FATAL_ERROR "control: ${SOURCE}/CMakeLists.txt no longer links bmds::deterministic "
                        "as `PRIVATE arm bmds::deterministic)`: update this test")
  endif()
  file(WRITE ${BUILD}/source/CMakeLists.txt "${_control}")
  set(SOURCE ${BUILD}/source)
endif()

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
set(_missing)
foreach(_line IN LISTS _lines)
  list(FIND _expected "${_line}" _at)
  if(_at EQUAL -1)
    string(APPEND _missing "  ${_line}\n")
  endif()
endforeach()
if(CONTROL_WITHOUT_DETERMINISTIC)
  if(NOT _missing)
    message(FATAL_ERROR "control: without bmds::deterministic the output still equals the "
                        "firmware example's: the comparison cannot see FMA contraction")
  endif()
  message("control: without bmds::deterministic the output differs, as it must:\n${_missing}")
elseif(_missing)
  message(FATAL_ERROR "output differs from the in-tree firmware example (${EXPECTED}); not "
                      "there:\n${_missing}full output:\n${_out}")
else()
  message("identical to the in-tree firmware example's lines (${EXPECTED}):\n${_out}")
endif()
