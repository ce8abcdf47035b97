# Benchmarks (Google Benchmark from Debian's libbenchmark-dev): programs that print numbers,
# never timed assertions. See README.md for how to read them.
find_package(benchmark REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

set(_bench_includes ${PROJECT_SOURCE_DIR}/tests/golden ${PROJECT_SOURCE_DIR}/tests)
set(_bench_defs BMDS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

# The timed calls as a user's controller translation unit contains them (user_controller.hpp):
# one object per user build and kind of call (1 evaluate, 2 integrate_step, 3 evaluate_gmr),
# so that each model is used from one place, as in a controller's step function. Flags (after
# CMAKE_CXX_FLAGS_RELEASE on the command line, so their -O wins):
#   board:   the README's controller flags, -O2 with bmds::deterministic, -fno-exceptions -fno-rtti
#   release: the same at -O3 (CMake's Release default, what bm_add_model users get from it)
#   fast:    -O3 -march=x86-64-v3 -ffp-contract=fast (AVX2, FMA, Eigen vectorized; last bits
#            may differ from the deterministic builds)
set(_bench_user_board -O2 -fno-exceptions -fno-rtti)
set(_bench_user_release -O3 -fno-exceptions -fno-rtti)
set(_bench_user_fast -O3 -march=x86-64-v3 -ffp-contract=fast -fno-exceptions -fno-rtti)
function(bmds_add_bench_user_objects build_name out_var)
  string(TOLOWER ${build_name} _b)
  set(_objects "")
  foreach(_kind 1 2 3)
    set(_t bench_user_${_b}_${_kind})
    add_library(${_t} OBJECT user_controller.cpp)
    target_include_directories(${_t} PRIVATE ${_bench_includes})
    target_link_libraries(${_t} PRIVATE bmds::runtime bmds::warnings)
    if(NOT _b STREQUAL "fast")
      target_link_libraries(${_t} PRIVATE bmds::deterministic)
    endif()
    target_compile_options(${_t} PRIVATE ${_bench_user_${_b}})
    target_compile_definitions(${_t} PRIVATE BMDS_BENCH_KIND=${_kind}
                                             BMDS_BENCH_BUILD=k${build_name})
    list(APPEND _objects $<TARGET_OBJECTS:${_t}>)
  endforeach()
  set(${out_var} ${_objects} PARENT_SCOPE)
endfunction()
bmds_add_bench_user_objects(Board _board_objects)
bmds_add_bench_user_objects(Release _release_objects)
bmds_add_bench_user_objects(Fast _fast_objects)

# Deterministic build: the flags the runtime documents for bit-identical outputs, in the
# board (-O2) and release (-O3) user builds.
add_executable(bench_evaluate_deterministic bench_evaluate.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp ${_board_objects} ${_release_objects})
target_link_libraries(bench_evaluate_deterministic PRIVATE bmds::runtime bmds::model
                      bmds::deterministic benchmark::benchmark)
target_compile_definitions(bench_evaluate_deterministic PRIVATE ${_bench_defs}
                           BMDS_BENCH_FLAVOUR="deterministic")

# Fast build. Every Eigen user in the binary must see the same flags (-march changes Eigen's
# alignment and so its ABI, the user objects' types included), so the model library's reader is
# compiled in here with them.
add_executable(bench_evaluate_fast bench_evaluate.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp ${_fast_objects}
  ${PROJECT_SOURCE_DIR}/model/src/model_file.cpp
  ${PROJECT_SOURCE_DIR}/model/src/atomic_write.cpp
  ${PROJECT_SOURCE_DIR}/model/src/packed_model.cpp
  ${PROJECT_SOURCE_DIR}/model/src/printable.cpp
  ${PROJECT_SOURCE_DIR}/model/src/read_file.cpp)
target_include_directories(bench_evaluate_fast PRIVATE ${PROJECT_SOURCE_DIR}/model/include)
target_link_libraries(bench_evaluate_fast PRIVATE bmds::runtime nlohmann_json::nlohmann_json
                      benchmark::benchmark)
target_compile_options(bench_evaluate_fast PRIVATE -O3 -march=x86-64-v3 -ffp-contract=fast)
target_compile_definitions(bench_evaluate_fast PRIVATE ${_bench_defs} BMDS_BENCH_FLAVOUR="fast"
                           BMDS_BENCH_FAST)

# Instruction counts per evaluation under callgrind (instructions.sh).
add_executable(instruction_probe instruction_probe.cpp ${_board_objects} ${_release_objects})
target_link_libraries(instruction_probe PRIVATE bmds::runtime bmds::model bmds::deterministic)
target_compile_definitions(instruction_probe PRIVATE ${_bench_defs})

foreach(_t bench_evaluate_deterministic bench_evaluate_fast instruction_probe)
  target_include_directories(${_t} PRIVATE ${_bench_includes})
  target_link_libraries(${_t} PRIVATE bmds::warnings)
endforeach()
# GCC 12 -O3 false positives inside Eigen's dynamic-size products (the common way uses them)
# and in its AVX-512 intrinsics; a source property so that it follows bmds::warnings.
set_source_files_properties(bench_evaluate.cpp instruction_probe.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp PROPERTIES
  COMPILE_OPTIONS "-Wno-null-dereference;-Wno-maybe-uninitialized")

# Optionally the same benchmarks on your own trained model (e.g. a LASA shape):
#   cmake --preset release -DBMDS_BENCH_MODEL=/path/to/model.json
set(BMDS_BENCH_MODEL "" CACHE FILEPATH "A model file to benchmark in addition to the fixtures")
if(BMDS_BENCH_MODEL AND TARGET bmds)
  bm_add_model(TARGET bmds_bench_user_model MODEL ${BMDS_BENCH_MODEL} NAME user SCALAR double
               HEADER user_model.hpp)
  bm_add_model(TARGET bmds_bench_user_modelf MODEL ${BMDS_BENCH_MODEL} NAME userf SCALAR float)
  foreach(_t bench_evaluate_deterministic bench_evaluate_fast instruction_probe
             bench_user_board_1 bench_user_board_2 bench_user_board_3 bench_user_release_1
             bench_user_release_2 bench_user_release_3 bench_user_fast_1 bench_user_fast_2
             bench_user_fast_3)
    target_link_libraries(${_t} PRIVATE bmds_bench_user_model bmds_bench_user_modelf)
    target_compile_definitions(${_t} PRIVATE BMDS_BENCH_USER_MODEL="${BMDS_BENCH_MODEL}")
  endforeach()
endif()
