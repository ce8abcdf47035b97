# bm_add_model(TARGET <target> MODEL <model.json> [SCALAR double|float] [NAME <namespace>]
#              [HEADER <file name>] [CHECK_SAMPLES <n>])
#
# Runs `bmds codegen` at build time on MODEL (re-run when the model or the generator changes)
# and creates the INTERFACE library <target>: link it and `#include "<NAME>_model.hpp"` (or
# HEADER). NAME defaults to <target>, SCALAR to double. The generator is the `bmds` target of
# this build, or the executable in BMDS_CODEGEN_EXECUTABLE when set.
function(bm_add_model)
  cmake_parse_arguments(ARG "" "TARGET;MODEL;SCALAR;NAME;HEADER;CHECK_SAMPLES" "" ${ARGN})
  if(NOT ARG_TARGET OR NOT ARG_MODEL)
    message(FATAL_ERROR "bm_add_model: TARGET and MODEL are required")
  endif()
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "bm_add_model: unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT ARG_SCALAR)
    set(ARG_SCALAR double)
  endif()
  if(NOT ARG_SCALAR MATCHES "^(double|float)$")
    message(FATAL_ERROR "bm_add_model(${ARG_TARGET}): SCALAR must be double or float")
  endif()
  if(NOT ARG_NAME)
    set(ARG_NAME ${ARG_TARGET})
  endif()
  if(NOT ARG_HEADER)
    set(ARG_HEADER ${ARG_NAME}_model.hpp)
  endif()
  set(_checks)
  if(DEFINED ARG_CHECK_SAMPLES)
    set(_checks --check-samples ${ARG_CHECK_SAMPLES})
  endif()
  if(BMDS_CODEGEN_EXECUTABLE)
    set(_generator ${BMDS_CODEGEN_EXECUTABLE})
    set(_generator_dep)
  elseif(TARGET bmds)
    set(_generator $<TARGET_FILE:bmds>)
    set(_generator_dep bmds)
  else()
    message(FATAL_ERROR "bm_add_model(${ARG_TARGET}): no generator: build the `bmds` tool in this "
                        "project or set BMDS_CODEGEN_EXECUTABLE")
  endif()
  get_filename_component(_model ${ARG_MODEL} ABSOLUTE)
  set(_dir ${CMAKE_CURRENT_BINARY_DIR}/bm_models/${ARG_TARGET})
  set(_header ${_dir}/${ARG_HEADER})
  add_custom_command(
    OUTPUT ${_header}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_dir}
    COMMAND ${_generator} codegen ${_model} -o ${_header} --name ${ARG_NAME} --scalar ${ARG_SCALAR}
            ${_checks}
    DEPENDS ${_model} ${_generator_dep}
    COMMENT "bmds codegen ${ARG_MODEL} -> ${ARG_HEADER} (${ARG_SCALAR})"
    VERBATIM)
  add_custom_target(${ARG_TARGET}_codegen DEPENDS ${_header})
  add_library(${ARG_TARGET} INTERFACE)
  add_dependencies(${ARG_TARGET} ${ARG_TARGET}_codegen)
  target_include_directories(${ARG_TARGET} INTERFACE ${_dir})
  target_link_libraries(${ARG_TARGET} INTERFACE bmds::runtime)
  set_target_properties(${ARG_TARGET} PROPERTIES BMDS_MODEL_HEADER ${_header})
endfunction()
