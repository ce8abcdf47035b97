find_package(CLI11 REQUIRED)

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
target_link_libraries(bmds PRIVATE bmds::trainer bmds::codegen bmds::evaluation CLI11::CLI11 bmds::warnings)
target_compile_definitions(bmds PRIVATE BMDS_VERSION_STRING="${PROJECT_VERSION}")
# The same name in this tree and from an installed package (packaging/): bm_add_model uses it.
add_executable(bmds::bmds ALIAS bmds)
