# A host program on the installed model component: reads a model file at run time and
# evaluates it through the runtime over the packed view (find_package(... COMPONENTS model)).
cmake_minimum_required(VERSION 3.25)
project(bmds_model_component LANGUAGES CXX)
find_package(bmds 0.2 CONFIG REQUIRED COMPONENTS model)
add_executable(read_model read_model.cpp)
target_link_libraries(read_model PRIVATE bmds::model)
