# `cpack -G DEB` in the build folder: bmds_<version>_<arch>.deb with the install tree under
# /usr. Depends: what dpkg-shlibdeps finds for the tool (libmatio, libstdc++...) plus Eigen's
# headers, which the runtime includes, and nlohmann-json's, which the model library's include.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME bmds)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Binary Merging: stable dynamical systems from demonstrations, malloc-free C++ runtime")
set(CPACK_PACKAGE_DESCRIPTION
    "bmds learns a stable dynamical system from demonstrations (Binary Merging, Khansari-Zadeh \
and Billard, ICRA 2010), generates a constexpr C++17 header for it, and evaluates it with a \
header-only runtime without heap, exceptions or I/O, bit-identical on x86-64 and Cortex-M. \
The package holds the bmds tool, the runtime headers and the CMake package (find_package(bmds)).")
set(CPACK_PACKAGE_CONTACT "bmds developers")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4), nlohmann-json3-dev (>= 3)")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "cmake (>= 3.25), g++, gnuplot-nox")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "gcc-arm-none-eabi, picolibc-arm-none-eabi, libstdc++-arm-none-eabi-picolibc, qemu-system-arm")
include(CPack)
