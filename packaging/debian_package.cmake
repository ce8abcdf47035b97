# `cpack -G DEB` in the build folder: bmds_<version>_<arch>.deb (the tool, the runtime, the CMake
# package, the model library) and python3-bmds_<version>_<arch>.deb (the Python module), with the
# install tree under /usr. Depends: what dpkg-shlibdeps finds for the binaries (libstdc++,
# zlib...) plus the headers the installed headers include (Eigen; nlohmann-json for the
# model library) and, for the module, Debian's python3 and numpy.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME bmds)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "bmds developers")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# Depends from dpkg-shlibdeps on the packages' ELF files (cpack_shlibs_depends.cmake).
set(CPACK_PROJECT_CONFIG_FILE ${CMAKE_CURRENT_BINARY_DIR}/cpack_project_config.cmake)
set(CPACK_BMDS_WORK_DIR ${CMAKE_CURRENT_BINARY_DIR})
set(_elf_files "set(CPACK_BMDS_ELF_FILES_BMDS [[$<TARGET_FILE:bmds>]])\n")
if(TARGET bmds_python)
  string(APPEND _elf_files "set(CPACK_BMDS_ELF_FILES_PYTHON [[$<TARGET_FILE:bmds_python>]])\n")
endif()
file(GENERATE OUTPUT ${CPACK_PROJECT_CONFIG_FILE} CONTENT
     "${_elf_files}include([[${CMAKE_CURRENT_LIST_DIR}/cpack_shlibs_depends.cmake]])\n")

set(CPACK_DEBIAN_BMDS_PACKAGE_NAME bmds)
set(CPACK_DEBIAN_BMDS_PACKAGE_SECTION science)
set(CPACK_COMPONENT_BMDS_DESCRIPTION
    "Binary Merging: stable dynamical systems from demonstrations, malloc-free C++ runtime
bmds learns a stable dynamical system from demonstrations (Binary Merging, Khansari-Zadeh and
Billard, ICRA 2010), generates a constexpr C++17 header for it, and evaluates it with a
header-only runtime without heap, exceptions or I/O, bit-identical on x86-64 and Cortex-M.
This package holds the bmds tool, the runtime headers and the CMake package (find_package(bmds)).")
set(CPACK_DEBIAN_BMDS_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4), nlohmann-json3-dev (>= 3)")
set(CPACK_DEBIAN_BMDS_PACKAGE_RECOMMENDS "cmake (>= 3.25), g++, gnuplot-nox")
set(CPACK_DEBIAN_BMDS_PACKAGE_SUGGESTS
    "gcc-arm-none-eabi, picolibc-arm-none-eabi, libstdc++-arm-none-eabi-picolibc, qemu-system-arm, python3-bmds")

set(CPACK_COMPONENTS_ALL bmds)
if(TARGET bmds_python)
  list(APPEND CPACK_COMPONENTS_ALL python)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-bmds)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
  set(CPACK_COMPONENT_PYTHON_DESCRIPTION
      "Binary Merging: train, evaluate and generate code for stable dynamical systems in Python
The bmds module: load demonstrations (LASA .mat, CSV), train a BM model, evaluate it on numpy
arrays with the real-time runtime's evaluator, save it in the model file that the bmds tool
and bm_add_model read, and write its constexpr C++ header.")
  get_target_property(_python bmds_python BMDS_PYTHON_VERSION)  # built for this minor version
  string(REGEX REPLACE "^([0-9]+)\\.([0-9]+)$" "\\1" _major ${_python})
  string(REGEX REPLACE "^([0-9]+)\\.([0-9]+)$" "\\2" _minor ${_python})
  math(EXPR _next "${_minor} + 1")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS
      "python3 (>= ${_python}), python3 (<< ${_major}.${_next}), python3-numpy")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_RECOMMENDS "python3-matplotlib, bmds (= ${PROJECT_VERSION})")
endif()
include(CPack)
