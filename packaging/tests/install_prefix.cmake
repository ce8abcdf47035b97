# `cmake --install` of this build into PREFIX (from scratch), then the installed tree's checks.
# -DBMDS_BINARY_DIR=<build> -DBMDS_SOURCE_DIR=<source> -DPREFIX=<dir> -DVERSION=<x.y.z>
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/installed_tree_checks.cmake)
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BMDS_BINARY_DIR} --prefix ${PREFIX}
                OUTPUT_QUIET ERROR_VARIABLE _err RESULT_VARIABLE _rc)
if(NOT _rc STREQUAL "0")
  message(FATAL_ERROR "cmake --install ${BMDS_BINARY_DIR} --prefix ${PREFIX} failed:\n${_err}")
endif()
bmds_check_installed_tree(${PREFIX} ${VERSION})
