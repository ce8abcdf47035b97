# Code generator: model file -> constexpr C++ header (docs/codegen.md). Offline: may allocate.
add_library(bmds_codegen STATIC
  src/checked_header.cpp
  src/float_literal.cpp
  src/generate_header.cpp
)
add_library(bmds::codegen ALIAS bmds_codegen)
target_include_directories(bmds_codegen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# bmds::model only: the generator must not link the trainer (or libmatio through it).
target_link_libraries(bmds_codegen PUBLIC bmds::model PRIVATE bmds::warnings)
target_compile_definitions(bmds_codegen PRIVATE BMDS_VERSION_STRING="${PROJECT_VERSION}")
target_compile_features(bmds_codegen PUBLIC cxx_std_17)
