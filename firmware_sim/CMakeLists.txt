# Simulated joint servos, the CAN protocol and its transports, and the joint-space controller
# (docs/firmware-sim.md, docs/can-protocol.md). The core takes time and I/O as parameters; only
# socketcan_port.cpp and wall_clock.cpp touch the OS.
add_library(bmds_firmware_sim STATIC
  src/bus_load.cpp
  src/candump_log.cpp
  src/virtual_bus.cpp
  src/servo_node.cpp
  src/katana_arm.cpp
  src/hoap3_arm.cpp
  src/hoap3_drawing.cpp
  src/katana_task.cpp
  src/socketcan_port.cpp
  src/bus_paced.cpp
  src/wall_clock.cpp
)
add_library(bmds::firmware_sim ALIAS bmds_firmware_sim)
target_include_directories(bmds_firmware_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bmds_firmware_sim
  PUBLIC bmds::runtime Eigen3::Eigen bmds::deterministic
  PRIVATE bmds::warnings)
target_compile_features(bmds_firmware_sim PUBLIC cxx_std_17)

# Programs, with CLI11 (header-only) for their options (tools/tool_cli.hpp). The servo
# simulator, the controller and the trace checker also run inside the VM (vm/), so they are
# linked statically there unless a sanitizer is on. Sanitizer builds have no VM test, so no
# test runs these four there: they stay out of `all` (buildable by name).
find_package(CLI11 REQUIRED)
set(_bmds_fw_static -static)
set(_bmds_fw_exclude FALSE)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(_bmds_fw_static "")
  set(_bmds_fw_exclude TRUE)
endif()
foreach(_tool servo_sim can_controller trace_check can_busload)
  add_executable(bmds_${_tool} tools/${_tool}_main.cpp)
  target_link_libraries(bmds_${_tool} PRIVATE bmds::firmware_sim CLI11::CLI11 bmds::warnings)
  target_link_options(bmds_${_tool} PRIVATE ${_bmds_fw_static})
  set_target_properties(bmds_${_tool} PROPERTIES EXCLUDE_FROM_ALL ${_bmds_fw_exclude})
endforeach()


# Where the `vcan` VM test (registered in tests/CMakeLists.txt) keeps Debian's kernel.
set(BMDS_VM_CACHE_DIR "${PROJECT_SOURCE_DIR}/build/vm-cache" CACHE PATH
    "Where the VM test keeps Debian's kernel between runs")

# Offline programs of the Katana scenario (may allocate; the model library reads and writes
# their files).
add_executable(bmds_katana_demos tools/katana_demos_main.cpp)
target_link_libraries(bmds_katana_demos
  PRIVATE bmds::firmware_sim bmds::model bmds::trainer CLI11::CLI11 bmds::warnings)
add_executable(bmds_katana_sim tools/katana_sim_main.cpp tools/katana_plots.cpp)
target_link_libraries(bmds_katana_sim
  PRIVATE bmds::firmware_sim bmds::model bmds::trainer CLI11::CLI11 bmds::warnings)

# Benchmark (not a test): wall-clock jitter of the loop, run by bench/run_jitter_benchmark.sh.
if(BMDS_BUILD_BENCHMARKS)
  add_executable(bmds_can_jitter bench/can_jitter_main.cpp)
  target_link_libraries(bmds_can_jitter PRIVATE bmds::firmware_sim CLI11::CLI11 bmds::warnings)
endif()

# The scenario on a generated header (the shipping path): configure with
# -DBMDS_KATANA_MODEL=/path/to/katana_model.json to build bmds_katana_sim_generated, which runs
# the compiled-in model with `--model generated`. Needs bm_add_model (cmake/BmdsModel.cmake).
set(BMDS_KATANA_MODEL "" CACHE FILEPATH "Trained Katana model (JSON) to compile into bmds_katana_sim_generated")
if(BMDS_KATANA_MODEL)
  if(NOT COMMAND bm_add_model)
    include(BmdsModel OPTIONAL)
  endif()
  if(NOT COMMAND bm_add_model)
    message(FATAL_ERROR "BMDS_KATANA_MODEL needs bm_add_model (cmake/BmdsModel.cmake, code generator)")
  endif()
  bm_add_model(TARGET bmds_katana_ds MODEL ${BMDS_KATANA_MODEL} SCALAR double NAME katana_ds)
  add_executable(bmds_katana_sim_generated tools/katana_sim_main.cpp tools/katana_plots.cpp)
  target_link_libraries(bmds_katana_sim_generated
    PRIVATE bmds::firmware_sim bmds::model bmds::trainer bmds_katana_ds CLI11::CLI11
            bmds::warnings)
  target_compile_definitions(bmds_katana_sim_generated PRIVATE
    BMDS_KATANA_MODEL_HEADER="katana_ds_model.hpp" BMDS_KATANA_MODEL_NAMESPACE=katana_ds)
endif()
