find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch2 v2 needs its main compiled once. Unoptimised: the runner is not what the tests measure,
# and -O3 takes twice as long to compile it (27 s against 14 s).
add_library(bmds_catch_main OBJECT catch_main.cpp)
set_source_files_properties(catch_main.cpp PROPERTIES COMPILE_OPTIONS -O0)
target_link_libraries(bmds_catch_main PUBLIC Catch2::Catch2)

# Tests that need the LASA dataset find it here (or in $BMDS_LASA_DIR; the rule is
# evaluation::find_lasa_mat_dir). Without it they print the skip marker, which ctest reports as
# skipped; where CI is set they fail instead (tests/support/lasa.hpp).
set(BMDS_TEST_ENV "BMDS_LASA_DIR_DEFAULT=${BMDS_LASA_DIR}")
set(BMDS_TEST_SKIP_MARKER "BMDS_TEST_SKIPPED")

function(bmds_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE bmds_catch_main ${ARG_LIBS} bmds::warnings)
  target_compile_features(${name} PRIVATE cxx_std_17)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE BMDS_TEST_SKIP_MARKER="${BMDS_TEST_SKIP_MARKER}")
  set(_properties ENVIRONMENT "${BMDS_TEST_ENV}" SKIP_REGULAR_EXPRESSION "${BMDS_TEST_SKIP_MARKER}")
  if(ARG_LABELS)
    list(APPEND _properties LABELS "${ARG_LABELS}")
  endif()
  catch_discover_tests(${name} PROPERTIES ${_properties})
endfunction()

bmds_add_test(test_portable_exp SOURCES test_portable_exp.cpp LIBS bmds::runtime bmds::deterministic)
bmds_add_test(test_portable_log SOURCES test_portable_log.cpp LIBS bmds::runtime bmds::deterministic)
bmds_add_test(test_smooth_field SOURCES test_smooth_field.cpp LIBS bmds::model)
target_compile_definitions(test_smooth_field PRIVATE BMDS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# The loader tests write bad .mat files with libmatio.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
bmds_add_test(test_load_demonstrations SOURCES test_load_demonstrations.cpp
  LIBS bmds::trainer bmds::evaluation PkgConfig::MATIO)

# Hostile .mat files: written byte by byte (support/mat5_writer.hpp) and by libmatio.
find_package(ZLIB REQUIRED)
bmds_add_test(test_hostile_mat SOURCES test_hostile_mat.cpp LIBS bmds::trainer PkgConfig::MATIO ZLIB::ZLIB)
target_include_directories(test_hostile_mat PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

bmds_add_test(test_trainer_steps SOURCES test_trainer_steps.cpp LIBS bmds::trainer)
bmds_add_test(test_train_example SOURCES test_train_example.cpp LIBS bmds::trainer)
target_include_directories(test_train_example PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
bmds_add_test(test_train_repair SOURCES test_train_repair.cpp LIBS bmds::trainer)
target_include_directories(test_train_repair PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
bmds_add_test(test_train_certificate SOURCES test_train_certificate.cpp LIBS bmds::trainer)
bmds_add_test(test_band_selection SOURCES test_band_selection.cpp LIBS bmds::trainer)
bmds_add_test(test_added_plane_points SOURCES test_added_plane_points.cpp LIBS bmds::trainer)
bmds_add_test(test_simulate SOURCES test_simulate.cpp LIBS bmds::trainer)
bmds_add_test(test_merge_checks SOURCES test_merge_checks.cpp LIBS bmds::trainer)
bmds_add_test(test_train_lyapunov SOURCES test_train_lyapunov.cpp LIBS bmds::trainer)
bmds_add_test(test_train_lasa SOURCES test_train_lasa.cpp LIBS bmds::trainer bmds::evaluation LABELS lasa)
target_include_directories(test_train_lasa PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
bmds_add_test(test_sha256 SOURCES test_sha256.cpp LIBS bmds::model)

# Hand-made fixture models (tests/support): independent of the trainer.
add_library(bmds_test_fixtures STATIC support/fixture_models.cpp)
target_include_directories(bmds_test_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bmds_test_fixtures PUBLIC bmds::model PRIVATE bmds::warnings)
add_executable(make_fixture_model support/make_fixture_model.cpp)
target_link_libraries(make_fixture_model PRIVATE bmds_test_fixtures bmds::warnings)

# Code generator and runtime. The golden headers under golden/ are the generator's
# committed output; test_codegen_drift regenerates them and byte-compares.
set(BMDS_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(BMDS_GOLDEN_DIR ${CMAKE_CURRENT_SOURCE_DIR}/golden)
function(bmds_add_runtime_test name)
  bmds_add_test(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${BMDS_GOLDEN_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE BMDS_TEST_DATA_DIR="${BMDS_TEST_DATA_DIR}"
                                             BMDS_GOLDEN_DIR="${BMDS_GOLDEN_DIR}")
  # GCC 12 at -O3 reports false null dereferences inside Eigen's dynamic-size products, which
  # the oracle uses on purpose; our own code is clean of them (runtime/ and codegen/ keep it on).
  # (a source property: it must come after bmds::warnings on the command line)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  set_source_files_properties(${ARG_SOURCES} PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
endfunction()
bmds_add_runtime_test(test_equivalence SOURCES test_equivalence.cpp
  LIBS bmds::model bmds::runtime bmds::deterministic)
bmds_add_runtime_test(test_codegen SOURCES test_codegen.cpp LIBS bmds::codegen bmds_test_fixtures)
bmds_add_runtime_test(test_runtime_properties SOURCES test_runtime_properties.cpp
  LIBS bmds::runtime bmds::model bmds::deterministic)
bmds_add_runtime_test(test_runtime_extremes SOURCES test_runtime_extremes.cpp
  LIBS bmds::runtime bmds::deterministic)
bmds_add_runtime_test(test_no_allocation SOURCES test_no_allocation.cpp support/allocation_counter.cpp
  LIBS bmds::runtime bmds::model)

# The code generator links the model library, never the trainer: a program linking
# bmds::codegen alone must not need zlib, which only the trainer's .mat reader links;
# --no-as-needed records every library of its link line, used or not. The controls must be
# caught: the same program linking the trainer as well, and the `bmds` tool. No program of
# ours needs libmatio any more (only the tests that write .mat files with it).
find_program(BMDS_READELF NAMES readelf REQUIRED)
add_executable(codegen_link_probe codegen_link_probe.cpp)
target_link_libraries(codegen_link_probe PRIVATE bmds::codegen bmds::warnings)
add_executable(codegen_link_probe_with_trainer codegen_link_probe.cpp)
target_link_libraries(codegen_link_probe_with_trainer PRIVATE bmds::codegen bmds::trainer
                      bmds::warnings)
set(_needed ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_needed_libraries.cmake)
foreach(_probe codegen_link_probe codegen_link_probe_with_trainer)
  target_link_options(${_probe} PRIVATE -Wl,--no-as-needed)
endforeach()
add_test(NAME codegen_links_no_trainer COMMAND ${CMAKE_COMMAND} -DREADELF=${BMDS_READELF}
  -DBINARY=$<TARGET_FILE:codegen_link_probe> -DLIBRARY=^libz[.] -DEXPECT=absent -P ${_needed})
add_test(NAME codegen_links_no_trainer_control_trainer COMMAND ${CMAKE_COMMAND}
  -DREADELF=${BMDS_READELF} -DBINARY=$<TARGET_FILE:codegen_link_probe_with_trainer>
  -DLIBRARY=^libz[.] -DEXPECT=present -P ${_needed})
if(TARGET bmds)
  add_test(NAME codegen_links_no_trainer_control_bmds COMMAND ${CMAKE_COMMAND}
    -DREADELF=${BMDS_READELF} -DBINARY=$<TARGET_FILE:bmds> -DLIBRARY=^libz[.] -DEXPECT=present
    -P ${_needed})
  add_test(NAME bmds_links_no_matio COMMAND ${CMAKE_COMMAND} -DREADELF=${BMDS_READELF}
    -DBINARY=$<TARGET_FILE:bmds> -DLIBRARY=^libmatio -DEXPECT=absent -P ${_needed})
  add_test(NAME bmds_links_no_matio_control COMMAND ${CMAKE_COMMAND} -DREADELF=${BMDS_READELF}
    -DBINARY=$<TARGET_FILE:test_hostile_mat> -DLIBRARY=^libmatio -DEXPECT=present -P ${_needed})
endif()

# Plain executables (no Catch2: it needs exceptions) for the real-time build variants.
function(bmds_add_runtime_program name source)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${BMDS_GOLDEN_DIR})
  target_link_libraries(${name} PRIVATE bmds::runtime bmds::deterministic bmds::warnings)
endfunction()
bmds_add_runtime_program(test_no_exceptions test_no_exceptions.cpp)
target_compile_options(test_no_exceptions PRIVATE -fno-exceptions -fno-rtti)
add_test(NAME runtime_without_exceptions_and_rtti COMMAND test_no_exceptions)
bmds_add_runtime_program(test_eigen_no_malloc test_eigen_no_malloc.cpp)
target_compile_options(test_eigen_no_malloc PRIVATE -UNDEBUG -fno-exceptions -fno-rtti)
add_test(NAME runtime_eigen_no_malloc COMMAND test_eigen_no_malloc)
add_test(NAME runtime_eigen_no_malloc_positive_control COMMAND test_eigen_no_malloc --allocate)
set_tests_properties(runtime_eigen_no_malloc_positive_control PROPERTIES
  PASS_REGULAR_EXPRESSION "heap allocation is forbidden")
bmds_add_runtime_test(test_lyapunov_field SOURCES test_lyapunov_field.cpp LIBS bmds::model)
bmds_add_runtime_test(test_tree_model SOURCES test_tree_model.cpp LIBS bmds::model bmds::runtime
  bmds::deterministic)
bmds_add_runtime_test(test_golden_bits SOURCES test_golden_bits.cpp
  LIBS bmds::runtime bmds::model bmds::deterministic)

# End to end through the `bmds` tool (when this build has it).
if(TARGET bmds)
  # bm_add_model runs the generator at build time; a user-style C++17 program links the result.
  bm_add_model(TARGET bmds_test_angle_model MODEL data/chain_d2_k8.json SCALAR float NAME angle)
  add_executable(test_user_style user_style/user_controller.cpp)
  target_link_libraries(test_user_style PRIVATE bmds_test_angle_model)
  set_target_properties(test_user_style PROPERTIES CXX_STANDARD 17 CXX_EXTENSIONS OFF)
  target_compile_options(test_user_style PRIVATE -fno-exceptions -fno-rtti -Wall -Wextra
                                                 -Wpedantic -Werror)
  add_test(NAME codegen_user_style_program COMMAND test_user_style)

  # `bmds --version` prints the project's version, which is the package's (packaging/).
  string(REPLACE "." "\\." _version_regex ${PROJECT_VERSION})
  add_test(NAME bmds_version_is_project_version COMMAND bmds --version)
  set_tests_properties(bmds_version_is_project_version PROPERTIES
    PASS_REGULAR_EXPRESSION "^bmds ${_version_regex}\n$")

  add_test(NAME bmds_plot_draws_model_demos_and_key COMMAND ${CMAKE_COMMAND}
    -DBMDS=$<TARGET_FILE:bmds> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/plot_out
    -DMODEL=${BMDS_TEST_DATA_DIR}/example_trained.json
    -DMODEL_6D=${BMDS_TEST_DATA_DIR}/chain_d6_k15.json
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/run_plot_cli.cmake)

  set(_cli ${CMAKE_CURRENT_SOURCE_DIR}/cmake/run_codegen_cli.cmake)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
  add_test(NAME codegen_cli_matches_golden COMMAND ${CMAKE_COMMAND}
    -DBMDS=$<TARGET_FILE:bmds> -DMODEL=${BMDS_TEST_DATA_DIR}/chain_d2_k8.json
    -DOUT=${_out}/chain2f.hpp -DNAME=chain2f -DSCALAR=float
    -DGOLDEN=${BMDS_GOLDEN_DIR}/chain_d2_k8_float.hpp -P ${_cli})
  add_test(NAME codegen_cli_refuses_non_spd_sigma COMMAND ${CMAKE_COMMAND}
    -DBMDS=$<TARGET_FILE:bmds> -DMODEL=${BMDS_TEST_DATA_DIR}/bad_sigma_d2_k8.json
    -DOUT=${_out}/bad.hpp -DNAME=bad -DSCALAR=double
    "-DEXPECT_ERROR=bad_sigma_d2_k8.json: field 'gaussians\\[3\\].sigma': not positive definite"
    -P ${_cli})
  # More than 1% of the sampled points fail (b): uncertified, refused unless allowed; --strict
  # refuses any sampled failure.
  add_test(NAME codegen_cli_strict_refuses_unstable_model COMMAND ${CMAKE_COMMAND}
    -DBMDS=$<TARGET_FILE:bmds> -DMODEL=${BMDS_TEST_DATA_DIR}/random_d3_k6.json
    -DOUT=${_out}/unstable_strict.hpp -DNAME=unstable -DSCALAR=double -DEXTRA=--strict
    "-DEXPECT_ERROR=random_d3_k6.json: field 'gaussians': condition \\(b\\) of Theorem 1 fails"
    -P ${_cli})
  add_test(NAME codegen_cli_refuses_sampled_violations COMMAND ${CMAKE_COMMAND}
    -DBMDS=$<TARGET_FILE:bmds> -DMODEL=${BMDS_TEST_DATA_DIR}/random_d3_k6.json
    -DOUT=${_out}/unstable.hpp -DNAME=unstable -DSCALAR=double
    "-DEXPECT_ERROR=random_d3_k6.json: field 'gaussians': condition \\(b\\) of Theorem 1 fails.*refused: the model's stability certificate does not hold"
    -P ${_cli})
  add_test(NAME codegen_cli_allow_uncertified_sampled_warns COMMAND ${CMAKE_COMMAND}
    -DBMDS=$<TARGET_FILE:bmds> -DMODEL=${BMDS_TEST_DATA_DIR}/random_d3_k6.json
    -DOUT=${_out}/unstable_lenient.hpp -DNAME=unstable -DSCALAR=double -DEXTRA=--allow-uncertified
    "-DEXPECT_WARNING=warning: .*random_d3_k6.json: condition \\(b\\) of Theorem 1 fails" -P ${_cli})
  # A model file whose training certificate does not hold is refused unless allowed; the
  # same file stating that it holds is generated (the control).
  set(_uncertified "{\"holds\": false, \"reason\": \"(b) fails at 30 validation points\"}")
  add_test(NAME codegen_cli_refuses_uncertified_model COMMAND ${CMAKE_COMMAND}
    -DBMDS=$<TARGET_FILE:bmds> -DMODEL=${BMDS_TEST_DATA_DIR}/chain_d2_k8.json
    -DOUT=${_out}/uncertified.hpp -DNAME=chain2 -DSCALAR=double "-DCERTIFICATE=${_uncertified}"
    "-DEXPECT_ERROR=field 'report.certificate.holds': the training certificate does not hold: '\\(b\\) fails at 30 validation points'; refused: the model's stability certificate does not hold \\(--allow-uncertified"
    -P ${_cli})
  add_test(NAME codegen_cli_allow_uncertified_warns COMMAND ${CMAKE_COMMAND}
    -DBMDS=$<TARGET_FILE:bmds> -DMODEL=${BMDS_TEST_DATA_DIR}/chain_d2_k8.json
    -DOUT=${_out}/uncertified_allowed.hpp -DNAME=chain2 -DSCALAR=double
    "-DCERTIFICATE=${_uncertified}" -DEXTRA=--allow-uncertified
    "-DEXPECT_WARNING=warning: .*certificate does not hold.*because of --allow-uncertified"
    -P ${_cli})
  add_test(NAME codegen_cli_certified_model_is_written COMMAND ${CMAKE_COMMAND}
    -DBMDS=$<TARGET_FILE:bmds> -DMODEL=${BMDS_TEST_DATA_DIR}/chain_d2_k8.json
    -DOUT=${_out}/certified.hpp -DNAME=chain2 -DSCALAR=double
    "-DCERTIFICATE={\"holds\": true, \"reason\": \"\"}"
    "-DEXPECT_WARNING=certified.hpp: namespace chain2, d = 2, K = 8" -P ${_cli})
  add_test(NAME codegen_cli_refuses_malformed_certificate COMMAND ${CMAKE_COMMAND}
    -DBMDS=$<TARGET_FILE:bmds> -DMODEL=${BMDS_TEST_DATA_DIR}/chain_d2_k8.json
    -DOUT=${_out}/malformed_certificate.hpp -DNAME=chain2 -DSCALAR=double
    "-DCERTIFICATE={\"holds\": \"yes\"}"
    "-DEXPECT_ERROR=field 'report.certificate.holds': must be true or false" -P ${_cli})
  # --name: each name either refused with a clear message or compiling after every standard
  # header (C++17 and GNU++17); and the reserved list covers this compiler's headers.
  set(_reserved_dir ${PROJECT_SOURCE_DIR}/codegen/reserved_names)
  set(_row6_names exp errno NULL EOF M_PI INT_MAX size_t FILE stdin printf malloc sqrt abs index
                  y0 j1 linux unix typeof stdout stderr assert offsetof SIZE_MAX int8_t uint64_t
                  time clock signal raise div exit fabs log pow floor std bmds Eigen tm)
  add_test(NAME codegen_names_compile_or_are_refused COMMAND ${CMAKE_COMMAND}
    -DBMDS=$<TARGET_FILE:bmds> -DMODEL=${BMDS_TEST_DATA_DIR}/chain_d2_k8.json
    -DCXX=${CMAKE_CXX_COMPILER} -DRUNTIME_INCLUDE=${PROJECT_SOURCE_DIR}/runtime/include
    -DEIGEN_INCLUDE=${EIGEN3_INCLUDE_DIR} -DHEADERS=${_reserved_dir}/standard_headers.txt
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/model_names "-DNAMES=${_row6_names}"
    "-DGOOD=angle;sine;Scalar;View;State;evaluate;vector;chrono;my_robot_v2"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_model_names.cmake)
  if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")  # a check of the sources, as clang-format's
    add_executable(check_model_names support/check_model_names.cpp)
    target_link_libraries(check_model_names PRIVATE bmds::codegen bmds::warnings)
    add_test(NAME codegen_reserved_names_cover_this_compiler COMMAND ${CMAKE_COMMAND}
      -DFIND=${_reserved_dir}/find_reserved_names.sh -DCXX=${CMAKE_CXX_COMPILER}
      -DRUNTIME_INCLUDE=${PROJECT_SOURCE_DIR}/runtime/include -DEIGEN_INCLUDE=${EIGEN3_INCLUDE_DIR}
      -DCHECKER=$<TARGET_FILE:check_model_names> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/reserved_names
      -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_reserved_names.cmake)
  endif()

  # The tool against hostile input, as a user runs it (memory and CPU time bounded).
  find_package(nlohmann_json 3 REQUIRED)
  bmds_add_test(test_hostile_cli SOURCES test_hostile_cli.cpp LIBS ZLIB::ZLIB nlohmann_json::nlohmann_json)
  target_include_directories(test_hostile_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_hostile_cli PRIVATE BMDS_EXECUTABLE="$<TARGET_FILE:bmds>"
                                                      BMDS_TEST_DATA_DIR="${BMDS_TEST_DATA_DIR}")
  add_dependencies(test_hostile_cli bmds)

  add_test(NAME codegen_cli_refuses_bad_name COMMAND ${CMAKE_COMMAND}
    -DBMDS=$<TARGET_FILE:bmds> -DMODEL=${BMDS_TEST_DATA_DIR}/chain_d2_k8.json
    -DOUT=${_out}/badname.hpp -DNAME=namespace -DSCALAR=double
    "-DEXPECT_ERROR=cannot name the model.s namespace: a C\\+\\+ keyword" -P ${_cli})
endif()

bmds_add_test(test_can_protocol SOURCES firmware_sim/test_can_protocol.cpp LIBS bmds::firmware_sim)
bmds_add_test(test_can_bus_load SOURCES firmware_sim/test_can_bus_load.cpp LIBS bmds::firmware_sim)
bmds_add_test(test_can_candump SOURCES firmware_sim/test_can_candump.cpp LIBS bmds::firmware_sim)
bmds_add_test(test_can_closed_loop SOURCES firmware_sim/test_can_closed_loop.cpp LIBS bmds::firmware_sim)
bmds_add_test(test_can_commanded_acceleration SOURCES firmware_sim/test_can_commanded_acceleration.cpp
  LIBS bmds::firmware_sim)
bmds_add_test(test_can_kinematics SOURCES firmware_sim/test_can_kinematics.cpp LIBS bmds::firmware_sim)
bmds_add_test(test_can_faults SOURCES firmware_sim/test_can_faults.cpp LIBS bmds::firmware_sim)
bmds_add_test(test_can_no_alloc SOURCES firmware_sim/test_can_no_alloc.cpp
  support/allocation_counter.cpp LIBS bmds::firmware_sim)
target_include_directories(test_can_no_alloc PRIVATE ${BMDS_GOLDEN_DIR})
# Replacing the global operator new/delete on top of malloc/free is what that test is about.
target_compile_options(test_can_no_alloc PRIVATE -Wno-mismatched-new-delete)
# The `vcan` test: real SocketCAN on Debian's kernel inside qemu (firmware_sim/vm/), one boot for
# every CAN scenario. Sanitizer builds cannot link the guest programs statically: release runs it.
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME vcan_socketcan_vm
    COMMAND ${PROJECT_SOURCE_DIR}/firmware_sim/vm/run_vm_tests.sh ${CMAKE_CURRENT_BINARY_DIR}/vm
            ${BMDS_VM_CACHE_DIR} $<TARGET_FILE:bmds_servo_sim> $<TARGET_FILE:bmds_can_controller>
            $<TARGET_FILE:bmds_trace_check>)
  set_tests_properties(vcan_socketcan_vm PROPERTIES LABELS vcan SKIP_RETURN_CODE 77 TIMEOUT 400
                       RUN_SERIAL TRUE)
endif()
bmds_add_test(test_can_katana_task SOURCES firmware_sim/test_can_katana_task.cpp LIBS bmds::firmware_sim)
bmds_add_test(test_can_model_field SOURCES firmware_sim/test_can_model_field.cpp LIBS bmds::firmware_sim)
target_include_directories(test_can_model_field PRIVATE ${BMDS_GOLDEN_DIR})
bmds_add_test(test_can_katana_scenario SOURCES firmware_sim/test_can_katana_scenario.cpp LIBS bmds::firmware_sim bmds::trainer)
bmds_add_test(test_can_hoap3_drawing SOURCES firmware_sim/test_can_hoap3_drawing.cpp LIBS bmds::firmware_sim bmds::trainer)
bmds_add_test(test_can_dbc SOURCES firmware_sim/test_can_dbc.cpp LIBS bmds::firmware_sim)
target_compile_definitions(test_can_dbc PRIVATE BMDS_DBC_PATH="${PROJECT_SOURCE_DIR}/firmware_sim/bmds_joints.dbc")


bmds_add_test(test_metrics SOURCES test_metrics.cpp LIBS bmds::evaluation)
bmds_add_test(test_gmr_em SOURCES test_gmr_em.cpp LIBS bmds::evaluation)
bmds_add_test(test_verifier SOURCES test_verifier.cpp LIBS bmds::evaluation)
if(TARGET bmds)
  # `bmds verify` end to end on hand-made model files (one stable, one with a spurious
  # attractor at (-5, 2) in original coordinates).
  add_test(NAME bmds_verify_passes_stable_model
    COMMAND bmds verify ${CMAKE_CURRENT_SOURCE_DIR}/data/verify_stable_model.json --fine-grid 0 --random 32)
  set_tests_properties(bmds_verify_passes_stable_model PROPERTIES PASS_REGULAR_EXPRESSION "PASS: 288/288")
  add_test(NAME bmds_verify_reports_what_a_robot_feels COMMAND ${CMAKE_COMMAND}
    -DBMDS=$<TARGET_FILE:bmds> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/verify_feel_out
    -DMODEL=${CMAKE_CURRENT_SOURCE_DIR}/data/example_trained.json
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/run_verify_feel.cmake)
  add_test(NAME bmds_verify_flags_spurious_attractor
    COMMAND bmds verify ${CMAKE_CURRENT_SOURCE_DIR}/data/verify_spurious_model.json --fine-grid 0 --random 32)
  set_tests_properties(bmds_verify_flags_spurious_attractor PROPERTIES
    PASS_REGULAR_EXPRESSION "FAIL spurious attractor at \\(-4\\.99")
  # ... and says so in its exit code: exactly 1 (2 is bad input or usage).
  set(_exit ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_exit_code.cmake)
  set(_spurious ${CMAKE_CURRENT_SOURCE_DIR}/data/verify_spurious_model.json)
  add_test(NAME bmds_verify_exits_1_on_failure COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:bmds>
    "-DARGS=verify|${_spurious}|--fine-grid|0|--random|0" -DEXPECTED_CODE=1 -P ${_exit})
  # Control: a usage error (exit 2) must not pass for that exit code 1.
  add_test(NAME bmds_verify_exit_check_refuses_usage_error COMMAND ${CMAKE_COMMAND}
    -DPROGRAM=$<TARGET_FILE:bmds> "-DARGS=verify|${_spurious}|--no-such-option" -DEXPECTED_CODE=1
    -P ${_exit})
  set_tests_properties(bmds_verify_exit_check_refuses_usage_error PROPERTIES
    PASS_REGULAR_EXPRESSION "exit code 2, expected 1")
endif()
bmds_add_test(test_lwpr_dmp SOURCES test_lwpr_dmp.cpp LIBS bmds::evaluation)
bmds_add_test(test_plots_benchmark SOURCES test_plots_benchmark.cpp LIBS bmds::evaluation)
# The Katana scenario's gnuplot figures (gnuplot is in scripts/setup and in CI).
# bmds_katana_sim reads its demonstrations as `bmds train` does (trainer::load_demonstrations):
# a bad field is refused with exit 2 and that reader's message, naming the line and the field.
add_test(NAME katana_sim_reads_demos_as_bmds_train COMMAND ${CMAKE_COMMAND}
  -DPROGRAM=$<TARGET_FILE:bmds_katana_sim>
  "-DARGS=--demos|${CMAKE_CURRENT_SOURCE_DIR}/data/katana_demos_bad_field.csv" -DEXPECTED_CODE=2
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_exit_code.cmake)
set_tests_properties(katana_sim_reads_demos_as_bmds_train PROPERTIES
  PASS_REGULAR_EXPRESSION "katana_demos_bad_field\\.csv:3: field 'x6': not a number"
  FAIL_REGULAR_EXPRESSION "exit code [0-9]+, expected")
# Every firmware_sim program (cli::parse): 0 after --help, 2 for an unknown option and for a value
# that its own check refuses after parsing; the range cases are each program's check_options.
# Sanitizer builds leave the VM's programs out of `all` (firmware_sim/CMakeLists.txt).
foreach(_tool bmds_servo_sim bmds_can_controller bmds_trace_check bmds_can_busload bmds_katana_demos
    bmds_katana_sim)
  get_target_property(_excluded ${_tool} EXCLUDE_FROM_ALL)
  if(_excluded)
    continue()
  endif()
  add_test(NAME ${_tool}_help_exits_0 COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${_tool}>
    "-DARGS=--help" -DEXPECTED_CODE=0 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_exit_code.cmake)
  add_test(NAME ${_tool}_usage_error_exits_2 COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${_tool}>
    "-DARGS=--no-such-option" -DEXPECTED_CODE=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_exit_code.cmake)
endforeach()
foreach(_tool bmds_servo_sim bmds_can_controller)
  get_target_property(_excluded ${_tool} EXCLUDE_FROM_ALL)
  if(_excluded)
    continue()
  endif()
  add_test(NAME ${_tool}_refused_value_exits_2 COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${_tool}>
    "-DARGS=--iface|vcan0|--duration-s|-1" -DEXPECTED_CODE=2
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_exit_code.cmake)
endforeach()
add_test(NAME bmds_katana_sim_refused_value_exits_2 COMMAND ${CMAKE_COMMAND}
  -DPROGRAM=$<TARGET_FILE:bmds_katana_sim>
  "-DARGS=--demos|${CMAKE_CURRENT_SOURCE_DIR}/data/katana_demos_bad_field.csv|--duration-s|500"
  -DEXPECTED_CODE=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_exit_code.cmake)
set_tests_properties(bmds_katana_sim_refused_value_exits_2 PROPERTIES
  PASS_REGULAR_EXPRESSION "--duration-s: must be within" FAIL_REGULAR_EXPRESSION "exit code [0-9]+, expected")
add_test(NAME katana_sim_plots COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware_sim/check_katana_plots.sh
  $<TARGET_FILE:bmds_katana_demos> $<TARGET_FILE:bmds_katana_sim> ${CMAKE_CURRENT_BINARY_DIR}/katana_plots)
# `bmds benchmark` end to end on two LASA shapes (symlinked, never copied): tables, numbers,
# figures. About 10 s in a release build. Sanitizer builds leave it out: there it passes too but
# takes 95 s (57 s of CPU, measured on the 2-core machine), training four BM models and every
# baseline, code that test_plots_benchmark and the unit tests already run under the sanitizers.
if(TARGET bmds AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME bmds_benchmark_end_to_end COMMAND ${CMAKE_COMMAND}
    -DBMDS=$<TARGET_FILE:bmds> "-DSHAPES=Sine;Worm" -DSKIP_MARKER=${BMDS_TEST_SKIP_MARKER}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/benchmark_e2e -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/run_benchmark_cli.cmake)
  # COST: ctest -j starts the longest tests first (a clean checkout has no timings of its own).
  set_tests_properties(bmds_benchmark_end_to_end PROPERTIES LABELS lasa TIMEOUT 300 COST 80
                       ENVIRONMENT "${BMDS_TEST_ENV}" SKIP_REGULAR_EXPRESSION "${BMDS_TEST_SKIP_MARKER}")
endif()
# Formatting: every tracked C/C++ source of ours matches the committed .clang-format.
find_program(BMDS_CLANG_FORMAT NAMES clang-format-14 clang-format)
find_package(Git QUIET)
# A check of the sources, not of a build: sanitizer builds leave it to the release build.
if(BMDS_CLANG_FORMAT AND GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git" AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME sources_match_clang_format COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DCLANG_FORMAT=${BMDS_CLANG_FORMAT} -DGIT=${GIT_EXECUTABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_format.cmake)
  set_tests_properties(sources_match_clang_format PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:")
else()
  message(STATUS "clang-format or git not found: sources_match_clang_format is not registered")
endif()
