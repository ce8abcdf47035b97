cmake_minimum_required(VERSION 3.25)
project(bmds VERSION 0.2.0 LANGUAGES CXX)

# Binary Merging (Khansari-Zadeh & Billard, ICRA 2010): trainer, code generator, runtime.

option(BMDS_BUILD_TESTS "Build the test suite" ON)
option(BMDS_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(BMDS_WERROR "Treat warnings in our own code as errors" ON)
set(BMDS_LASA_DIR "${CMAKE_SOURCE_DIR}/../shared/lasa" CACHE PATH
    "LASA Handwriting Dataset folder (holding mat/); overridden by the BMDS_LASA_DIR env variable")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(BmdsWarnings)
include(BmdsModel)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(runtime)
if(CMAKE_CROSSCOMPILING)
  # Cross builds (toolchains/*.cmake, presets cross-*): the runtime, the firmware example and
  # the runtime tests that run on the target; the trainer and its libraries stay on the host.
  enable_testing()
  add_subdirectory(toolchains)
  return()
endif()
add_subdirectory(model)
add_subdirectory(trainer)
add_subdirectory(evaluation)
add_subdirectory(codegen)
add_subdirectory(apps)
add_subdirectory(firmware_sim)

if(BMDS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(toolchains)
endif()

if(BMDS_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
  add_subdirectory(benchmarks/trainer)
endif()
