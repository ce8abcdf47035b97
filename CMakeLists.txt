cmake_minimum_required(VERSION 3.25)
project(bmds VERSION 0.2.0 LANGUAGES CXX)

# Binary Merging (Khansari-Zadeh & Billard, ICRA 2010): trainer, code generator, runtime.

# Built on its own, bmds builds its tests and benchmarks and has install rules; pulled into
# another project (add_subdirectory, FetchContent) it builds the tool and libraries only.
option(BMDS_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(BMDS_BUILD_BENCHMARKS "Build the benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(BMDS_INSTALL "Install rules and the Debian package (packaging/)" ${PROJECT_IS_TOP_LEVEL})
option(BMDS_BUILD_PYTHON "Build the Python module (python/; pybind11, numpy)" ${PROJECT_IS_TOP_LEVEL})
option(BMDS_TEST_PACKAGE "Test the install tree, the consumer example and the Debian package"
       ON)
option(BMDS_WERROR "Treat warnings in our own code as errors" ON)
option(BMDS_FUZZ "Build the libFuzzer targets (clang; preset fuzz)" OFF)
set(BMDS_LASA_DIR "${PROJECT_SOURCE_DIR}/../shared/lasa" CACHE PATH
    "LASA Handwriting Dataset folder (holding mat/); overridden by the BMDS_LASA_DIR env variable")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
# The installed headers' own directory, as Eigen's include/eigen3: a cross compiler given it
# sees bmds' headers only, while <prefix>/include = /usr/include would give it the host's libc.
set(BMDS_INSTALL_INCLUDEDIR include/bmds-${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
# Pulled in by FetchContent with OVERRIDE_FIND_PACKAGE: find_package(bmds 0.2) then checks this
# tree's version as it would the installed package's (packaging/).
if(NOT PROJECT_IS_TOP_LEVEL AND EXISTS "${CMAKE_FIND_PACKAGE_REDIRECTS_DIR}/bmds-config.cmake")
  include(CMakePackageConfigHelpers)
  write_basic_package_version_file("${CMAKE_FIND_PACKAGE_REDIRECTS_DIR}/bmds-config-version.cmake"
                                   VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion
                                   ARCH_INDEPENDENT)
endif()
include(BmdsWarnings)
include(BmdsModel)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(runtime)
if(CMAKE_CROSSCOMPILING)
  # Cross builds (toolchains/*.cmake, presets cross-*): the runtime, the firmware example and
  # the runtime tests that run on the target; the trainer and its libraries stay on the host.
  if(BMDS_BUILD_TESTS)
    enable_testing()
    add_subdirectory(toolchains)
  endif()
  return()
endif()
add_subdirectory(model)
add_subdirectory(trainer)
add_subdirectory(evaluation)
add_subdirectory(codegen)
add_subdirectory(apps)
add_subdirectory(firmware_sim)
if(BMDS_BUILD_TESTS OR BMDS_FUZZ)
  add_subdirectory(fuzz)
endif()

if(BMDS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(toolchains)
endif()

if(BMDS_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(BMDS_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
  add_subdirectory(benchmarks/trainer)
endif()

if(BMDS_INSTALL)
  add_subdirectory(packaging)
endif()
