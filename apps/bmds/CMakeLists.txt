find_package(CLI11 REQUIRED)

# The options of `bmds train`, shared with the Python module's bmds.train (python/).
add_library(bmds_train_options STATIC train_options.cpp)
target_include_directories(bmds_train_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bmds_train_options PUBLIC bmds::trainer CLI11::CLI11 PRIVATE bmds::warnings)

add_executable(bmds
  commands.cpp
  main.cpp
  codegen_command.cpp
  example_command.cpp
  train_command.cpp
  verify_command.cpp
  benchmark_command.cpp
  plot_command.cpp
)
target_link_libraries(bmds PRIVATE bmds_train_options bmds::trainer bmds::codegen bmds::evaluation
                                   CLI11::CLI11 bmds::warnings)
target_compile_definitions(bmds PRIVATE BMDS_VERSION_STRING="${PROJECT_VERSION}")
# The same name in this tree and from an installed package (packaging/): bm_add_model uses it.
add_executable(bmds::bmds ALIAS bmds)
