# Fuzz targets (fuzz/README.md): the CSV reader, the .mat reader, the model reader with the
# validator, and codegen's name and number handling. Every build has the replay programs, which
# ctest runs over the generated seed corpora and the committed regression inputs
# (tests/data/fuzz/<target>/); a build with BMDS_FUZZ (preset `fuzz`: clang, libFuzzer,
# ASan + UBSan) also has the libFuzzer programs that scripts/fuzz runs in CI.
set(_fuzz_targets csv mat model codegen)
set(_fuzz_libs_csv bmds::demonstrations)
set(_fuzz_libs_mat bmds::demonstrations)
set(_fuzz_libs_model bmds::codegen bmds::model)
set(_fuzz_libs_codegen bmds::codegen)

add_executable(make_fuzz_seeds make_seeds.cpp)
target_include_directories(make_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
find_package(ZLIB REQUIRED)
target_link_libraries(make_fuzz_seeds PRIVATE bmds::demonstrations bmds::model ZLIB::ZLIB
                      bmds::warnings)

foreach(_t IN LISTS _fuzz_targets)
  add_executable(fuzz_${_t}_replay fuzz_${_t}.cpp replay_main.cpp)
  target_link_libraries(fuzz_${_t}_replay PRIVATE ${_fuzz_libs_${_t}} bmds::warnings)
  if(BMDS_FUZZ)
    add_executable(fuzz_${_t} fuzz_${_t}.cpp)
    target_link_libraries(fuzz_${_t} PRIVATE ${_fuzz_libs_${_t}} bmds::warnings)
    target_link_options(fuzz_${_t} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()

if(BMDS_BUILD_TESTS)
  set(_seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
  add_test(NAME fuzz_seeds COMMAND make_fuzz_seeds ${_seeds} ${PROJECT_SOURCE_DIR}/tests/data)
  set_tests_properties(fuzz_seeds PROPERTIES FIXTURES_SETUP fuzz_seeds)
  foreach(_t IN LISTS _fuzz_targets)
    set(_inputs ${_seeds}/${_t})
    if(EXISTS ${PROJECT_SOURCE_DIR}/tests/data/fuzz/${_t})
      list(APPEND _inputs ${PROJECT_SOURCE_DIR}/tests/data/fuzz/${_t})
    endif()
    add_test(NAME fuzz_${_t}_replay COMMAND fuzz_${_t}_replay ${_inputs})
    set_tests_properties(fuzz_${_t}_replay PROPERTIES FIXTURES_REQUIRED fuzz_seeds)
  endforeach()
endif()
