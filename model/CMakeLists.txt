# The model file and everything that reads, checks or packs it (offline: may allocate and
# throw): the schema (docs/model-format.md), the validator, the packed view the runtime
# evaluates, SHA-256, atomic file writes and the input error type. Shared by the trainer, the
# code generator and the evaluation; it depends on the runtime, Eigen and nlohmann-json only,
# so that `bmds codegen` links neither the trainer nor libmatio (checked by the test
# codegen_links_no_matio).
find_package(nlohmann_json 3 REQUIRED)

add_library(bmds_model STATIC
  src/atomic_write.cpp
  src/field_digest.cpp
  src/mixture_density.cpp
  src/model_file.cpp
  src/packed_model.cpp
  src/printable.cpp
  src/read_file.cpp
  src/sha256.cpp
  src/validate_model.cpp
)
add_library(bmds::model ALIAS bmds_model)
target_include_directories(bmds_model PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${BMDS_INSTALL_INCLUDEDIR}>)
# PUBLIC bmds::deterministic: the packed view is evaluated with the same arithmetic as the
# deterministic generated build, and every translation unit of a binary must see the same
# Eigen configuration (EIGEN_DONT_VECTORIZE changes Eigen's aligned allocation).
target_link_libraries(bmds_model
  PUBLIC bmds::runtime bmds::deterministic Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:bmds::warnings>)  # our warnings are not installed (packaging/)
target_compile_features(bmds_model PUBLIC cxx_std_17)
