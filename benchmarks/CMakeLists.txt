# Benchmarks (Google Benchmark from Debian's libbenchmark-dev): programs that print numbers,
# never timed assertions. See README.md for how to read them.
find_package(benchmark REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

set(_bench_includes ${PROJECT_SOURCE_DIR}/tests/golden ${PROJECT_SOURCE_DIR}/tests)
set(_bench_defs BMDS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

# Deterministic build: the flags the runtime documents for bit-identical outputs.
add_executable(bench_evaluate_deterministic bench_evaluate.cpp)
target_link_libraries(bench_evaluate_deterministic PRIVATE bmds::runtime bmds::model
                      bmds::deterministic benchmark::benchmark)
target_compile_definitions(bench_evaluate_deterministic PRIVATE ${_bench_defs}
                           BMDS_BENCH_FLAVOUR="deterministic" BMDS_BENCH_COUNT_MALLOC)

# Fast build: FP contraction (FMA) and Eigen vectorization for AVX2 CPUs (x86-64-v3); results may differ
# in the last bits from the deterministic build.
# Every Eigen user in the binary must see the same flags (-march changes Eigen's
# alignment and so its allocation ABI), so the model library's reader is compiled in here.
add_executable(bench_evaluate_fast bench_evaluate.cpp
  ${PROJECT_SOURCE_DIR}/model/src/model_file.cpp
  ${PROJECT_SOURCE_DIR}/model/src/atomic_write.cpp
  ${PROJECT_SOURCE_DIR}/model/src/packed_model.cpp)
target_include_directories(bench_evaluate_fast PRIVATE ${PROJECT_SOURCE_DIR}/model/include)
target_link_libraries(bench_evaluate_fast PRIVATE bmds::runtime nlohmann_json::nlohmann_json
                      benchmark::benchmark)
target_compile_options(bench_evaluate_fast PRIVATE -O3 -march=x86-64-v3 -ffp-contract=fast)
target_compile_definitions(bench_evaluate_fast PRIVATE ${_bench_defs} BMDS_BENCH_FLAVOUR="fast")

# Instruction counts per evaluation under callgrind (instructions.sh).
add_executable(instruction_probe instruction_probe.cpp)
target_link_libraries(instruction_probe PRIVATE bmds::runtime bmds::model bmds::deterministic)
target_compile_definitions(instruction_probe PRIVATE ${_bench_defs})

foreach(_t bench_evaluate_deterministic bench_evaluate_fast instruction_probe)
  target_include_directories(${_t} PRIVATE ${_bench_includes})
  target_link_libraries(${_t} PRIVATE bmds::warnings)
endforeach()
# GCC 12 -O3 false positives inside Eigen's dynamic-size products (the common way uses them)
# and in its AVX-512 intrinsics; a source property so that it follows bmds::warnings.
set_source_files_properties(bench_evaluate.cpp instruction_probe.cpp PROPERTIES
  COMPILE_OPTIONS "-Wno-null-dereference;-Wno-maybe-uninitialized")

# Optionally the same benchmarks on your own trained model (e.g. a LASA shape):
#   cmake --preset release -DBMDS_BENCH_MODEL=/path/to/model.json
set(BMDS_BENCH_MODEL "" CACHE FILEPATH "A model file to benchmark in addition to the fixtures")
if(BMDS_BENCH_MODEL AND TARGET bmds)
  bm_add_model(TARGET bmds_bench_user_model MODEL ${BMDS_BENCH_MODEL} NAME user SCALAR double
               HEADER user_model.hpp)
  bm_add_model(TARGET bmds_bench_user_modelf MODEL ${BMDS_BENCH_MODEL} NAME userf SCALAR float)
  foreach(_t bench_evaluate_deterministic bench_evaluate_fast instruction_probe)
    target_link_libraries(${_t} PRIVATE bmds_bench_user_model bmds_bench_user_modelf)
    target_compile_definitions(${_t} PRIVATE BMDS_BENCH_USER_MODEL="${BMDS_BENCH_MODEL}")
  endforeach()
endif()
