# Checks of an installed bmds tree (a `cmake --install` prefix), and the comparison of two
# trees (the prefix and the unpacked .deb); used by install_prefix.cmake and deb_package.cmake.

# ROOT: the prefix (holding bin/, include/, share/). VERSION: the project version.
function(bmds_check_installed_tree root version)
  string(REGEX MATCH "^[0-9]+\\.[0-9]+" _minor ${version})
  set(_include include/bmds-${_minor})
  foreach(_file bin/bmds ${_include}/bmds/runtime/evaluate.hpp
                ${_include}/bmds/runtime/stepper.hpp ${_include}/bmds/runtime/fingerprint.hpp
                share/cmake/bmds/bmdsConfig.cmake share/cmake/bmds/bmdsConfigVersion.cmake
                share/cmake/bmds/bmdsTargets.cmake share/cmake/bmds/BmdsModel.cmake
                share/bmds/examples/consumer/CMakeLists.txt
                share/bmds/toolchains/arm-none-eabi-cortex-m4f.cmake
                share/cmake/bmds/bmdsModelTargets.cmake ${_include}/bmds/model/model_file.hpp
                lib/libbmds_model.a)
    if(NOT EXISTS ${root}/${_file})
      message(FATAL_ERROR "${root}: ${_file} is missing")
    endif()
  endforeach()
  # The targets' include directory is bmds' own, never <prefix>/include: as /usr/include (the
  # Debian package) it would put the host's libc headers before a cross compiler's own.
  foreach(_file bmdsTargets.cmake bmdsModelTargets.cmake)
    file(STRINGS ${root}/share/cmake/bmds/${_file} _dirs REGEX "INTERFACE_INCLUDE_DIRECTORIES")
    if(NOT _dirs MATCHES "\"\\\${_IMPORT_PREFIX}/${_include}\"")
      message(FATAL_ERROR "${root}/share/cmake/bmds/${_file}: the include directory is not "
                          "<prefix>/${_include}: ${_dirs}")
    endif()
  endforeach()

  execute_process(COMMAND ${root}/bin/bmds --version OUTPUT_VARIABLE _out RESULT_VARIABLE _rc)
  if(NOT _rc STREQUAL "0" OR NOT _out STREQUAL "bmds ${version}\n")
    message(FATAL_ERROR "${root}/bin/bmds --version printed '${_out}' (exit ${_rc}), "
                        "expected 'bmds ${version}'")
  endif()

  # Relocatable: no installed CMake file may name the tree it was built from.
  foreach(_dir ${BMDS_SOURCE_DIR} ${BMDS_BINARY_DIR})
    foreach(_file bmdsConfig.cmake bmdsTargets.cmake bmdsModelTargets.cmake BmdsModel.cmake)
      file(READ ${root}/share/cmake/bmds/${_file} _text)
      string(FIND "${_text}" "${_dir}" _at)
      if(NOT _at EQUAL -1)
        message(FATAL_ERROR "${root}/share/cmake/bmds/${_file} names ${_dir}: not relocatable")
      endif()
    endforeach()
  endforeach()

  # find_package(bmds 0.2) takes 0.2.x only (0.x: a minor release may break), for 64-bit and
  # 32-bit (Cortex-M) builds alike; the controls must be refused.
  string(REGEX REPLACE "^([0-9]+)\\.([0-9]+).*" "\\1;\\2" _parts ${version})
  list(GET _parts 0 _major)
  list(GET _parts 1 _m)
  math(EXPR _next "${_m} + 1")
  math(EXPR _next_major "${_major} + 1")
  set(_refused ${_major}.${_next} ${_next_major}.0)
  if(_m GREATER 0)
    math(EXPR _prev "${_m} - 1")
    list(APPEND _refused ${_major}.${_prev})
  endif()
  set(_cases "${_minor}:8:TRUE" "${version}:4:TRUE")
  foreach(_want IN LISTS _refused)
    list(APPEND _cases "${_want}:8:FALSE")
  endforeach()
  foreach(_case IN LISTS _cases)
    string(REPLACE ":" ";" _case ${_case})
    list(GET _case 0 _want)
    list(GET _case 1 CMAKE_SIZEOF_VOID_P)
    list(GET _case 2 _expected)
    set(PACKAGE_FIND_VERSION ${_want})
    string(REPLACE "." ";" _parts ${_want})
    list(GET _parts 0 PACKAGE_FIND_VERSION_MAJOR)
    list(GET _parts 1 PACKAGE_FIND_VERSION_MINOR)
    set(PACKAGE_VERSION_COMPATIBLE)
    set(PACKAGE_VERSION_UNSUITABLE)
    include(${root}/share/cmake/bmds/bmdsConfigVersion.cmake)
    set(_got FALSE)
    if(PACKAGE_VERSION_COMPATIBLE AND NOT PACKAGE_VERSION_UNSUITABLE)
      set(_got TRUE)
    endif()
    if(NOT _got STREQUAL _expected)
      message(FATAL_ERROR "bmdsConfigVersion.cmake (${version}): a request for ${_want} "
                          "(pointer size ${CMAKE_SIZEOF_VOID_P}) gives ${_got}, expected ${_expected}")
    endif()
  endforeach()
  message("${root}: complete, bmds --version = ${version}, relocatable; the version file takes "
          "${_minor} and ${version} (also 32-bit) and refuses ${_refused}")

  # The Python module (PYTHON set: it is built): importable from the tree, the same version.
  if(PYTHON)
    execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${root}/lib/python3/dist-packages
                            PYTHONDONTWRITEBYTECODE=1 ${PYTHON} -c
                            "import bmds; print(bmds.__version__, bmds.__file__)"
                    OUTPUT_VARIABLE _out ERROR_VARIABLE _err RESULT_VARIABLE _rc)
    if(NOT _rc STREQUAL "0" OR NOT _out MATCHES "^${version} ${root}/lib/python3/dist-packages/")
      message(FATAL_ERROR "the installed module does not import as version ${version} from "
                          "${root}: ${_out}${_err}")
    endif()
    message("${root}: import bmds gives ${_out}")
  endif()
endfunction()

# Every file of ROOT as "path sha256" (symbolic links as "path -> target"), sorted.
function(bmds_tree_manifest root out_var)
  file(GLOB_RECURSE _files LIST_DIRECTORIES false RELATIVE ${root} ${root}/*)
  list(SORT _files)
  set(_manifest)
  foreach(_file IN LISTS _files)
    if(IS_SYMLINK ${root}/${_file})
      file(READ_SYMLINK ${root}/${_file} _target)
      list(APPEND _manifest "${_file} -> ${_target}")
    else()
      file(SHA256 ${root}/${_file} _hash)
      list(APPEND _manifest "${_file} ${_hash}")
    endif()
  endforeach()
  set(${out_var} "${_manifest}" PARENT_SCOPE)
endfunction()

# The entries of one manifest that the other lacks, both ways ("" when equal).
function(bmds_manifest_difference a b out_var)
  set(_only_a ${a})
  set(_only_b ${b})
  list(REMOVE_ITEM _only_a ${b})
  list(REMOVE_ITEM _only_b ${a})
  set(_text)
  foreach(_entry IN LISTS _only_a)
    string(APPEND _text "  only in the first: ${_entry}\n")
  endforeach()
  foreach(_entry IN LISTS _only_b)
    string(APPEND _text "  only in the second: ${_entry}\n")
  endforeach()
  set(${out_var} "${_text}" PARENT_SCOPE)
endfunction()
