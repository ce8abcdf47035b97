find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch2 v2 needs its main compiled once.
add_library(bmds_catch_main OBJECT catch_main.cpp)
target_link_libraries(bmds_catch_main PUBLIC Catch2::Catch2)

# Tests that need the LASA dataset find it here (or in $BMDS_LASA_DIR) and skip clearly
# when it is absent.
set(BMDS_TEST_ENV "BMDS_LASA_DIR_DEFAULT=${BMDS_LASA_DIR}")

function(bmds_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE bmds_catch_main ${ARG_LIBS} bmds::warnings)
  catch_discover_tests(${name} PROPERTIES ENVIRONMENT "${BMDS_TEST_ENV}" LABELS "${ARG_LABELS}")
endfunction()

bmds_add_test(test_portable_exp SOURCES test_portable_exp.cpp LIBS bmds::runtime bmds::deterministic)

# The loader tests write bad .mat files with libmatio.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
bmds_add_test(test_load_demonstrations SOURCES test_load_demonstrations.cpp
  LIBS bmds::trainer PkgConfig::MATIO)

bmds_add_test(test_trainer_steps SOURCES test_trainer_steps.cpp LIBS bmds::trainer)
bmds_add_test(test_train_example SOURCES test_train_example.cpp LIBS bmds::trainer)
target_include_directories(test_train_example PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
bmds_add_test(test_train_lasa SOURCES test_train_lasa.cpp LIBS bmds::trainer LABELS lasa)
target_include_directories(test_train_lasa PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
