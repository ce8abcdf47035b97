# `cpack -G DEB` of this build, then the packages' checks: bmds and (when the module is built)
# python3-bmds, each with its file name and version; their Depends name the package of every
# shared library their binaries need (dpkg-shlibdeps), and the headers and interpreter they
# need; apt can resolve them on this Debian (apt-get --simulate: nothing is installed); their
# files, unpacked with dpkg-deb -x into OUT/root, are the files of the `cmake --install` prefix
# byte for byte (PREFIX, tested by install_prefix.cmake and the consumer tests), so what holds
# for the prefix holds for the package.
# -DBMDS_BINARY_DIR=<build> -DBMDS_SOURCE_DIR=<source> -DCPACK=<cpack> -DOUT=<dir> -DVERSION=
# -DPREFIX=<installed prefix> [-DPYTHON=<interpreter>: the python3-bmds package is expected]
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/installed_tree_checks.cmake)  # bmds_tree_manifest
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

# One package: name, version, Depends (`needs`: names that must be there), the libraries of
# its ELF files (paths relative to the unpacked root), unpacked into OUT/root.
function(check_package package needs)
  set(_deb ${OUT}/${package}_${VERSION}_${_arch}.deb)
  if(NOT EXISTS ${_deb})
    message(FATAL_ERROR "cpack did not write ${_deb}")
  endif()
  run_step("dpkg-deb -f" dpkg-deb -f ${_deb} Package Version Depends)
  if(NOT _out MATCHES "Package: ${package}\n" OR NOT _out MATCHES "Version: ${VERSION}\n")
    message(FATAL_ERROR "${_deb}: wrong name or version:\n${_out}")
  endif()
  string(REGEX MATCH "Depends: [^\n]*" _depends "${_out}")
  string(REGEX REPLACE "^Depends: | \\([^)]*\\)" "" _names "${_depends}")  # names only
  string(REPLACE ", " ";" _names "${_names}")
  foreach(_need IN LISTS needs)
    if(NOT _need IN_LIST _names)
      message(FATAL_ERROR "${_deb}: ${_need} is not a dependency: ${_depends}")
    endif()
  endforeach()
  run_step("dpkg-deb -x" dpkg-deb -x ${_deb} ${OUT}/root)
  run_step("dpkg-deb -c" dpkg-deb -c ${_deb})
  string(REGEX MATCHALL "\\./usr/(bin/[^ \n]+|lib/python3/dist-packages/[^ \n]+\\.so)" _elves
         "${_out}")
  if(NOT _elves)
    message(FATAL_ERROR "${_deb}: no program or module inside")
  endif()
  set(_needed)  # "elf|library" for every NEEDED entry
  foreach(_elf IN LISTS _elves)
    run_step("readelf -d" readelf -d ${OUT}/root/${_elf})
    string(REGEX MATCHALL "Shared library: \\[[^]]+\\]" _entries "${_out}")
    foreach(_entry IN LISTS _entries)
      string(REGEX REPLACE "Shared library: \\[([^]]+)\\]" "${_elf}|\\1" _entry "${_entry}")
      list(APPEND _needed "${_entry}")
    endforeach()
  endforeach()
  # Their packages, in one query (a dpkg -S takes seconds): "zlib1g:amd64: /usr/lib/.../libz.so.1"
  set(_patterns ${_needed})
  list(TRANSFORM _patterns REPLACE "^[^|]*\\|" "*/")
  list(REMOVE_DUPLICATES _patterns)
  execute_process(COMMAND dpkg -S ${_patterns} OUTPUT_VARIABLE _owners_out)
  set(_owners)
  foreach(_entry IN LISTS _needed)
    string(REPLACE "|" ";" _entry "${_entry}")
    list(GET _entry 0 _elf)
    list(GET _entry 1 _lib)
    # The host architecture's copy (not e.g. libc6-arm64-cross's).
    string(REGEX REPLACE "([+.])" "\\\\\\1" _lib_regex "${_lib}")  # libstdc++.so.6
    string(REGEX MATCH "(^|\n)([^ \n:]+):${_arch}: [^\n]*/${_lib_regex}\n" _owner
           "${_owners_out}")
    set(_owner "${CMAKE_MATCH_2}")
    if(NOT _owner OR NOT _owner IN_LIST _names)
      message(FATAL_ERROR "${_deb}: ${_elf} needs ${_lib} (package '${_owner}'), which is not "
                          "in its ${_depends}")
    endif()
    list(APPEND _owners ${_owner})
  endforeach()
  list(REMOVE_DUPLICATES _owners)
  message("${_deb}: ${_depends}; the libraries of ${_elves} come from ${_owners}")
  set(_debs ${_debs} ${_deb} PARENT_SCOPE)
endfunction()

set(_debs)
check_package(bmds "libeigen3-dev;nlohmann-json3-dev")
if(PYTHON)
  check_package(python3-bmds "python3;python3-numpy")
endif()
run_step("apt-get --simulate install" apt-get --simulate install ${_debs})
foreach(_deb IN LISTS _debs)
  get_filename_component(_name ${_deb} NAME)
  string(REGEX REPLACE "_.*" "" _name ${_name})
  if(NOT _out MATCHES "Inst ${_name} ")
    message(FATAL_ERROR "apt-get --simulate install ${_debs} would not install ${_name}:\n${_out}")
  endif()
endforeach()
message("apt resolves the dependencies of ${_debs}")

bmds_tree_manifest(${OUT}/root/usr _package)
bmds_tree_manifest(${PREFIX} _prefix)
bmds_manifest_difference("${_package}" "${_prefix}" _difference)
if(_difference)
  message(FATAL_ERROR "the packages' files (${OUT}/root/usr) are not the prefix's (${PREFIX}):\n"
                      "${_difference}")
endif()
# The control: one file's hash changed must show.
list(GET _package 0 _first)
string(REGEX REPLACE " [0-9a-f]+$" " 0" _changed "${_first}")
set(_control ${_package})
list(REMOVE_AT _control 0)
list(INSERT _control 0 "${_changed}")
bmds_manifest_difference("${_control}" "${_prefix}" _difference)
if(NOT _difference MATCHES "only in the first: ${_changed}")
  message(FATAL_ERROR "control: a changed hash of ${_first} was not seen")
endif()
list(LENGTH _package _count)
message("the packages hold the ${_count} files of ${PREFIX}, byte for byte")
