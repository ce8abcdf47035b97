# bm_add_model(TARGET <target> MODEL <model.json> [SCALAR double|float] [NAME <namespace>]
#              [HEADER <file name>] [CHECK_SAMPLES <n>] [ALLOW_UNCERTIFIED])
#
# Runs `bmds codegen` at build time on MODEL (re-run when the model or the generator changes)
# and creates the INTERFACE library <target>: link it and `#include "<NAME>_model.hpp"` (or
# HEADER). NAME defaults to <target>, SCALAR to double. The generator is the executable in
# BMDS_CODEGEN_EXECUTABLE when set, else bmds::bmds: the `bmds` tool of this build (bmds's own
# tree, add_subdirectory or FetchContent) or the installed one (find_package(bmds)). It runs on
# the build machine, also when the project is cross-compiled: host tool, target runtime.
# A model whose stability certificate does not hold fails the build, unless ALLOW_UNCERTIFIED
# is given (`bmds codegen --allow-uncertified`: the header is written with a warning).
function(bm_add_model)
  cmake_parse_arguments(ARG "ALLOW_UNCERTIFIED" "TARGET;MODEL;SCALAR;NAME;HEADER;CHECK_SAMPLES" ""
                        ${ARGN})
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
  if(ARG_ALLOW_UNCERTIFIED)
    list(APPEND _checks --allow-uncertified)
  endif()
  # $<TARGET_FILE:...> rather than the target's name: CMake would prepend the cross-compiling
  # emulator to a target name, and the generator is a host program.
  if(BMDS_CODEGEN_EXECUTABLE)
    set(_generator ${BMDS_CODEGEN_EXECUTABLE})
    set(_generator_dep)
    if(IS_ABSOLUTE "${BMDS_CODEGEN_EXECUTABLE}")
      set(_generator_dep ${BMDS_CODEGEN_EXECUTABLE})
    endif()
  elseif(TARGET bmds::bmds)
    set(_generator $<TARGET_FILE:bmds::bmds>)
    set(_generator_dep bmds::bmds)
  else()
    message(FATAL_ERROR "bm_add_model(${ARG_TARGET}): no generator: find_package(bmds) for the "
                        "installed tool, build bmds in this project (add_subdirectory, "
                        "FetchContent), or set BMDS_CODEGEN_EXECUTABLE")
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
