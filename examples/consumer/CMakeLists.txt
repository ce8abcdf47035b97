# A project of your own that uses bmds (README "Use it in your project"): a 1 kHz controller
# over a model whose header bm_add_model generates at build time with the installed `bmds`.
#
#   native:     cmake -S . -B build -DCMAKE_PREFIX_PATH=<bmds prefix>
#   Cortex-M4F: cmake -S . -B build-m4f -DCMAKE_PREFIX_PATH=<bmds prefix>
#                 -DCMAKE_TOOLCHAIN_FILE=<bmds prefix>/share/bmds/toolchains/arm-none-eabi-cortex-m4f.cmake
#   then:       cmake --build build && ctest --test-dir build -V
#
# In the cross build the host's `bmds` writes the header and the runtime compiles for the
# target (host tool, target runtime); ctest runs the ELF under qemu-system-arm.
cmake_minimum_required(VERSION 3.25)
project(bmds_consumer LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(bmds 0.2 CONFIG REQUIRED)

# arm.json: a model file written by `bmds train` (here: a d = 2, K = 8 model). float: the
# Cortex-M4F's FPU is single precision.
bm_add_model(TARGET arm MODEL arm.json SCALAR float)

add_executable(controller controller.cpp)
# bmds::deterministic (-ffp-contract=off -fno-fast-math, EIGEN_DONT_VECTORIZE): the board
# computes exactly what the PC computed.
target_link_libraries(controller PRIVATE arm bmds::deterministic)
target_compile_options(controller PRIVATE -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic)

enable_testing()
add_test(NAME controller COMMAND controller)
