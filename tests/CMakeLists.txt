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

bmds_add_test(test_can_protocol SOURCES firmware_sim/test_can_protocol.cpp LIBS bmds::firmware_sim)
bmds_add_test(test_can_bus_load SOURCES firmware_sim/test_can_bus_load.cpp LIBS bmds::firmware_sim)
bmds_add_test(test_can_candump SOURCES firmware_sim/test_can_candump.cpp LIBS bmds::firmware_sim)
bmds_add_test(test_can_closed_loop SOURCES firmware_sim/test_can_closed_loop.cpp LIBS bmds::firmware_sim)
bmds_add_test(test_can_kinematics SOURCES firmware_sim/test_can_kinematics.cpp LIBS bmds::firmware_sim)
bmds_add_test(test_can_faults SOURCES firmware_sim/test_can_faults.cpp LIBS bmds::firmware_sim)
bmds_add_test(test_can_no_alloc SOURCES firmware_sim/test_can_no_alloc.cpp LIBS bmds::firmware_sim)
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
bmds_add_test(test_can_dbc SOURCES firmware_sim/test_can_dbc.cpp LIBS bmds::firmware_sim)
target_compile_definitions(test_can_dbc PRIVATE BMDS_DBC_PATH="${PROJECT_SOURCE_DIR}/firmware_sim/bmds_joints.dbc")
