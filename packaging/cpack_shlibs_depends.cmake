# Included by cpack (CPACK_PROJECT_CONFIG_FILE) before it packs: for DEB, each package's Depends
# gets the packages of the shared libraries its ELF files need, as dpkg-shlibdeps finds them.
# CPackDeb's own CPACK_DEBIAN_PACKAGE_SHLIBDEPS does the same but first runs `file` on every
# installed file to find the ELF ones (two processes a file, ~20 s of the package's 21 s here);
# the ELF files are known: CPACK_BMDS_ELF_FILES_<COMPONENT> (packaging/debian_package.cmake).
if(NOT CPACK_GENERATOR STREQUAL "DEB")
  return()
endif()
find_program(_bmds_shlibdeps dpkg-shlibdeps)
if(NOT _bmds_shlibdeps)
  message(FATAL_ERROR "dpkg-shlibdeps not found (package dpkg-dev): the Depends of the Debian "
                      "packages cannot be computed")
endif()
# dpkg-shlibdeps reads debian/control in its working directory; an empty one will do.
string(RANDOM _bmds_run)
set(_bmds_work ${CPACK_BMDS_WORK_DIR}/shlibdeps-${_bmds_run})
file(WRITE ${_bmds_work}/debian/control "")
foreach(_component IN LISTS CPACK_COMPONENTS_ALL)
  string(TOUPPER ${_component} _upper)
  if(NOT CPACK_BMDS_ELF_FILES_${_upper})
    continue()
  endif()
  execute_process(COMMAND ${_bmds_shlibdeps} -O ${CPACK_BMDS_ELF_FILES_${_upper}}
                  WORKING_DIRECTORY ${_bmds_work} OUTPUT_VARIABLE _out ERROR_VARIABLE _err
                  RESULT_VARIABLE _rc)
  if(NOT _rc STREQUAL "0" OR NOT _out MATCHES "^shlibs:Depends=([^\n]+)")
    message(FATAL_ERROR "dpkg-shlibdeps ${CPACK_BMDS_ELF_FILES_${_upper}} failed (exit ${_rc}):"
                        "\n${_out}${_err}")
  endif()
  set(CPACK_DEBIAN_${_upper}_PACKAGE_DEPENDS
      "${CMAKE_MATCH_1}, ${CPACK_DEBIAN_${_upper}_PACKAGE_DEPENDS}")
endforeach()
file(REMOVE_RECURSE ${_bmds_work})
