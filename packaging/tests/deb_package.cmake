# `cpack -G DEB` of this build, then the package's checks: its file name and version; its
# Depends name the package of every shared library the tool needs (dpkg-shlibdeps) and Eigen's
# headers, and apt can resolve them on this Debian (apt-get --simulate: nothing is installed);
# its files, unpacked with dpkg-deb -x into OUT/root, pass the installed tree's checks. The
# consumer test that follows builds against OUT/root/usr.
# -DBMDS_BINARY_DIR=<build> -DBMDS_SOURCE_DIR=<source> -DCPACK=<cpack> -DOUT=<dir> -DVERSION=
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/installed_tree_checks.cmake)
foreach(_tool dpkg dpkg-deb dpkg-shlibdeps readelf apt-get)
  find_program(_found_${_tool} ${_tool})
  if(NOT _found_${_tool})
    message("SKIP: ${_tool} not found: the Debian package is built and checked on Debian only")
    return()
  endif()
endforeach()

function(run_step what)
  execute_process(COMMAND ${ARGN} OUTPUT_VARIABLE _out ERROR_VARIABLE _err RESULT_VARIABLE _rc)
  if(NOT _rc STREQUAL "0")
    message(FATAL_ERROR "${what} failed (exit ${_rc}):\n${_out}${_err}")
  endif()
  set(_out "${_out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${OUT})
run_step("cpack" ${CPACK} -G DEB -B ${OUT} --config ${BMDS_BINARY_DIR}/CPackConfig.cmake)
run_step("dpkg --print-architecture" dpkg --print-architecture)
string(STRIP "${_out}" _arch)
set(_deb ${OUT}/bmds_${VERSION}_${_arch}.deb)
if(NOT EXISTS ${_deb})
  message(FATAL_ERROR "cpack did not write ${_deb}")
endif()

run_step("dpkg-deb -f" dpkg-deb -f ${_deb} Package Version Depends)
if(NOT _out MATCHES "Package: bmds\n" OR NOT _out MATCHES "Version: ${VERSION}\n")
  message(FATAL_ERROR "${_deb}: wrong name or version:\n${_out}")
endif()
string(REGEX MATCH "Depends: [^\n]*" _depends "${_out}")
string(REGEX REPLACE "^Depends: | \\([^)]*\\)" "" _names "${_depends}")  # names only
string(REPLACE ", " ";" _names "${_names}")
if(NOT "libeigen3-dev" IN_LIST _names)
  message(FATAL_ERROR "${_deb}: Eigen's headers (libeigen3-dev) are not a dependency: ${_depends}")
endif()

run_step("dpkg-deb -x" dpkg-deb -x ${_deb} ${OUT}/root)
run_step("readelf -d" readelf -d ${OUT}/root/usr/bin/bmds)
string(REGEX MATCHALL "Shared library: \\[[^]]+\\]" _needed "${_out}")
foreach(_entry IN LISTS _needed)
  string(REGEX REPLACE "Shared library: \\[([^]]+)\\]" "\\1" _lib "${_entry}")
  # The host architecture's copy (not e.g. libc6-arm64-cross's): "libmatio11:amd64: /usr/..."
  execute_process(COMMAND dpkg -S "*/${_lib}" OUTPUT_VARIABLE _owners_out)
  string(REGEX REPLACE "([+.])" "\\\\\\1" _lib_regex "${_lib}")  # libstdc++.so.6
  string(REGEX MATCH "(^|\n)([^ \n:]+):${_arch}: [^\n]*/${_lib_regex}" _owner "${_owners_out}")
  set(_owner "${CMAKE_MATCH_2}")
  if(NOT _owner OR NOT _owner IN_LIST _names)
    message(FATAL_ERROR "${_deb}: the tool needs ${_lib} (package '${_owner}'), which is not in "
                        "its ${_depends}")
  endif()
  list(APPEND _owners ${_owner})
endforeach()

run_step("apt-get --simulate install" apt-get --simulate install ${_deb})
if(NOT _out MATCHES "Inst bmds ")
  message(FATAL_ERROR "apt-get --simulate install ${_deb} would not install it:\n${_out}")
endif()

bmds_check_installed_tree(${OUT}/root/usr ${VERSION})
message("${_deb}: ${_depends}; the tool's libraries come from ${_owners}; apt resolves them")
