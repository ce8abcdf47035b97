# Training benchmark on the LASA shapes (a program that prints numbers, not a test).
add_executable(bmds_train_benchmark train_benchmark.cpp)
target_link_libraries(bmds_train_benchmark PRIVATE bmds::evaluation bmds::warnings)
