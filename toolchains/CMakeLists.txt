# The firmware example and the cross-target tests (docs/toolchains.md). Built in the host
# build (x86-64 reference, also with -march=native) and in every cross build (presets
# cross-aarch64, cross-m4f, cross-m7, cross-m3), where ctest runs the programs under QEMU
# through CMAKE_CROSSCOMPILING_EMULATOR.
#
# The models are the code generator's committed output under tests/golden (d = 2, K = 8 and
# d = 6, K = 15, float and double): cross builds need no host tool, and the host build's
# drift test (codegen_cli_matches_golden, test_codegen) keeps them byte-equal to what
# `bmds codegen` emits today.
set(_bmds_is_cortex_m FALSE)
if(CMAKE_SYSTEM_NAME STREQUAL "Generic" AND CMAKE_SYSTEM_PROCESSOR STREQUAL "arm")
  set(_bmds_is_cortex_m TRUE)
endif()

# The firmware also runs the consumer example's 1 kHz loop (examples/consumer/control_loop.hpp),
# so that the consumer built against the installed package can be compared with it, and the CAN
# controller's cycle (firmware_sim's header-only joint_controller.hpp).
set(_bmds_firmware_includes ${CMAKE_CURRENT_SOURCE_DIR}/firmware_example
                            ${PROJECT_SOURCE_DIR}/examples/consumer ${PROJECT_SOURCE_DIR}/firmware_sim/include)
add_library(bmds_firmware_models INTERFACE)
add_library(bmds::firmware_models ALIAS bmds_firmware_models)
target_include_directories(bmds_firmware_models INTERFACE ${PROJECT_SOURCE_DIR}/tests/golden
                                                          ${_bmds_firmware_includes})
target_link_libraries(bmds_firmware_models INTERFACE bmds::runtime bmds::deterministic)

function(bmds_add_firmware name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE bmds::firmware_models bmds::warnings)
  target_compile_options(${name} PRIVATE -fno-exceptions -fno-rtti)
endfunction()

bmds_add_firmware(firmware_example firmware_example/firmware_example.cpp)
bmds_add_firmware(evaluation_probe firmware_example/evaluation_probe.cpp)

# The emulator list travels through one argument of `cmake -P`.
if(CMAKE_CROSSCOMPILING)
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    string(REPLACE ";" "|" _emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
  else()
    set(_emulator MISSING)
  endif()
else()
  set(_emulator "")
endif()
set(_expected ${CMAKE_CURRENT_SOURCE_DIR}/firmware_example/expected_output.txt)

# Every target's output must equal the x86-64 reference byte for byte: the hashes of every
# evaluated velocity's bits and the hex-float final states.
function(bmds_add_firmware_output_test test_name target)
  add_test(NAME ${test_name}
    COMMAND ${CMAKE_COMMAND} "-DEMULATOR=${_emulator}" -DPROGRAM=$<TARGET_FILE:${target}>
            -DEXPECTED=${_expected} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/compare_output.cmake)
  set_tests_properties(${test_name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP: " TIMEOUT 300
                                               LABELS firmware)
endfunction()
# Negative control: the same program with FMA contraction allowed must NOT match the reference
# (one-ulp differences must show in the hash), where the CPU has FMA (x86-64 -march=native,
# AArch64, Cortex-M4F/M7; not the soft-float M3). Not through bmds::firmware_models: its
# -ffp-contract=off would come later on the command line and win.
include(CheckCXXSourceCompiles)
function(bmds_add_contraction_control test_name)
  set(CMAKE_REQUIRED_FLAGS ${ARGN})
  check_cxx_source_compiles(
    "#if !defined(__FMA__) && !defined(__ARM_FEATURE_FMA)\n#error no FMA\n#endif\nint main() { return 0; }"
    BMDS_TARGET_HAS_FMA)
  if(NOT BMDS_TARGET_HAS_FMA)
    return()
  endif()
  add_executable(firmware_example_fma firmware_example/firmware_example.cpp)
  target_include_directories(firmware_example_fma PRIVATE ${PROJECT_SOURCE_DIR}/tests/golden
                             ${_bmds_firmware_includes})
  target_link_libraries(firmware_example_fma PRIVATE bmds::runtime bmds::warnings)
  target_compile_definitions(firmware_example_fma PRIVATE EIGEN_DONT_VECTORIZE)
  # -O2: GCC forms FMAs in a pass that -O1 (the asan preset) does not run.
  target_compile_options(firmware_example_fma PRIVATE ${ARGN} -O2 -ffp-contract=fast
                                                      -fno-exceptions -fno-rtti)
  bmds_add_firmware_output_test(${test_name} firmware_example_fma)
  set_tests_properties(${test_name} PROPERTIES
    PASS_REGULAR_EXPRESSION "output differs from the x86-64 reference")
endfunction()

if(CMAKE_CROSSCOMPILING)
  bmds_add_firmware_output_test(firmware_${BMDS_TARGET_NAME}_matches_x86_64 firmware_example)
  bmds_add_contraction_control(firmware_${BMDS_TARGET_NAME}_with_fma_contraction_differs)
else()
  bmds_add_firmware_output_test(firmware_host_matches_x86_64_reference firmware_example)
  # The same source for the build machine's own CPU (FMA, AVX...): still the same bits.
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native BMDS_HAVE_MARCH_NATIVE)
  if(BMDS_HAVE_MARCH_NATIVE AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    bmds_add_firmware(firmware_example_native firmware_example/firmware_example.cpp)
    target_compile_options(firmware_example_native PRIVATE -march=native)
    bmds_add_firmware_output_test(firmware_host_native_matches_x86_64_reference
                                  firmware_example_native)
    bmds_add_contraction_control(firmware_host_native_with_fma_contraction_differs -march=native)
  endif()
  find_file(BMDS_CALLGRIND_H valgrind/callgrind.h)
  # (a measuring tool for callgrind: not in sanitizer builds)
  if(BMDS_CALLGRIND_H AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    bmds_add_firmware(evaluation_probe_callgrind firmware_example/evaluation_probe.cpp)
    target_compile_definitions(evaluation_probe_callgrind PRIVATE BMDS_PROBE_CALLGRIND)
  endif()
endif()

# The user's route (README): the host's `bmds codegen` run from the cross build through
# BMDS_CODEGEN_EXECUTABLE and bm_add_model, on the fixtures' model files. Same program, same
# expected output as with the committed headers.
if(CMAKE_CROSSCOMPILING AND BMDS_CODEGEN_EXECUTABLE)
  add_executable(firmware_example_codegen firmware_example/firmware_example.cpp)
  target_include_directories(firmware_example_codegen PRIVATE ${_bmds_firmware_includes})
  foreach(_m chain_d2_k8:chain2 chain_d6_k15:chain6)
    string(REPLACE ":" ";" _m ${_m})
    list(GET _m 0 _file)
    list(GET _m 1 _ns)
    bm_add_model(TARGET ${_ns}_generated MODEL ${PROJECT_SOURCE_DIR}/tests/data/${_file}.json
                 SCALAR double NAME ${_ns} HEADER ${_file}_double.hpp)
    bm_add_model(TARGET ${_ns}f_generated MODEL ${PROJECT_SOURCE_DIR}/tests/data/${_file}.json
                 SCALAR float NAME ${_ns}f HEADER ${_file}_float.hpp)
    target_link_libraries(firmware_example_codegen PRIVATE ${_ns}_generated ${_ns}f_generated)
  endforeach()
  target_link_libraries(firmware_example_codegen PRIVATE bmds::deterministic bmds::warnings)
  target_compile_options(firmware_example_codegen PRIVATE -fno-exceptions -fno-rtti)
  bmds_add_firmware_output_test(firmware_${BMDS_TARGET_NAME}_codegen_matches_x86_64
                                firmware_example_codegen)
endif()

if(_bmds_is_cortex_m)
  # Footprint: the same minimal program with and without the evaluation (toolchains/report.sh).
  # -fstack-usage writes .su files next to the objects (the report's static stack column).
  # Measuring tools, no tests: outside `all`; the target footprint_programs builds the eight
  # (scripts/test-cross does on one Cortex-M target; they compile what firmware_example does).
  add_custom_target(footprint_programs)
  foreach(_model chain2f chain2 chain6f chain6)
    foreach(_variant model baseline)
      set(_t footprint_${_model}_${_variant})
      bmds_add_firmware(${_t} firmware_example/footprint.cpp)
      set_target_properties(${_t} PROPERTIES EXCLUDE_FROM_ALL TRUE)
      add_dependencies(footprint_programs ${_t})
      target_compile_definitions(${_t} PRIVATE BMDS_FOOTPRINT_MODEL=${_model})
      if(_variant STREQUAL "baseline")
        target_compile_definitions(${_t} PRIVATE BMDS_FOOTPRINT_BASELINE)
      endif()
    endforeach()
  endforeach()
  target_compile_options(evaluation_probe PRIVATE -fstack-usage)

  # No heap on the target: the firmware ELF must not contain malloc, free, _sbrk or operator
  # new at all. The control program calls malloc: the same check must find it there.
  set(_forbidden "malloc|free|calloc|realloc|_sbrk|sbrk|_Znwj|_Znaj|_ZdlPv|_ZdaPv")
  bmds_add_firmware(firmware_heap_control firmware_example/heap_control.cpp)
  function(bmds_add_heap_symbol_test test_name target expect_found)
    add_test(NAME ${test_name}
      COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DELF=$<TARGET_FILE:${target}>
              "-DFORBIDDEN=${_forbidden}" -DEXPECT_FOUND=${expect_found}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_no_heap.cmake)
  endfunction()
  bmds_add_heap_symbol_test(firmware_example_links_no_heap firmware_example 0)
  bmds_add_heap_symbol_test(evaluation_probe_links_no_heap evaluation_probe 0)
  bmds_add_heap_symbol_test(heap_symbol_check_finds_malloc_in_control firmware_heap_control 1)
endif()

# Runtime tests on the target (their sources under tests/): the no-exceptions build everywhere;
# on AArch64 Linux also Eigen's allocation guard and the Catch2 bit-pattern and exp tests.
# Without an emulator they are registered as skipped, saying why.
function(bmds_add_target_test test_name)
  if(_emulator STREQUAL "MISSING")
    add_test(NAME ${test_name} COMMAND ${CMAKE_COMMAND} -E echo
             "SKIP: no emulator for this target (install qemu-user-static / qemu-system-arm and reconfigure)")
    set_tests_properties(${test_name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP: ")
  else()
    add_test(NAME ${test_name} COMMAND ${ARGN})
  endif()
endfunction()
if(CMAKE_CROSSCOMPILING)
  set(_tests ${PROJECT_SOURCE_DIR}/tests)
  bmds_add_firmware(test_no_exceptions ${_tests}/test_no_exceptions.cpp)
  bmds_add_target_test(runtime_without_exceptions_and_rtti test_no_exceptions)
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
    bmds_add_firmware(test_eigen_no_malloc ${_tests}/test_eigen_no_malloc.cpp)
    target_compile_options(test_eigen_no_malloc PRIVATE -UNDEBUG)
    bmds_add_target_test(runtime_eigen_no_malloc test_eigen_no_malloc)
    bmds_add_target_test(runtime_eigen_no_malloc_positive_control test_eigen_no_malloc --allocate)
    set_tests_properties(runtime_eigen_no_malloc_positive_control PROPERTIES
      PASS_REGULAR_EXPRESSION "heap allocation is forbidden")
    # Catch2 v2 is one header; the host's /usr/include must not reach the cross compiler, so
    # the header is copied into the build tree.
    find_file(BMDS_CATCH2_HEADER catch2/catch.hpp PATHS /usr/include NO_CMAKE_FIND_ROOT_PATH)
    if(BMDS_CATCH2_HEADER)
      configure_file(${BMDS_CATCH2_HEADER} ${CMAKE_CURRENT_BINARY_DIR}/catch2_include/catch2/catch.hpp
                     COPYONLY)
      add_library(bmds_cross_catch_main OBJECT ${_tests}/catch_main.cpp)
      target_include_directories(bmds_cross_catch_main SYSTEM PUBLIC
                                 ${CMAKE_CURRENT_BINARY_DIR}/catch2_include)
      add_executable(test_golden_bits ${_tests}/test_golden_bits.cpp
                                      ${PROJECT_SOURCE_DIR}/model/src/sha256.cpp)
      target_include_directories(test_golden_bits PRIVATE ${PROJECT_SOURCE_DIR}/model/include)
      add_executable(test_portable_exp ${_tests}/test_portable_exp.cpp)
      foreach(_t test_golden_bits test_portable_exp)
        target_link_libraries(${_t} PRIVATE bmds_cross_catch_main bmds::firmware_models
                                            bmds::warnings)
        bmds_add_target_test(${_t} ${_t})
      endforeach()
    else()
      message(WARNING "Catch2 (catch2/catch.hpp) not found: test_golden_bits and "
                      "test_portable_exp are not cross-built")
    endif()
  endif()
endif()
