# Offline trainer: may allocate and throw. Everything here is linked into the `bmds` tool.
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)

# Reading demonstrations (docs/input-formats.md): its own library, so that the fuzz targets
# (fuzz/) build the readers without the training code.
add_library(bmds_demonstrations STATIC
  src/load_csv.cpp
  src/load_demonstrations.cpp
  src/load_mat.cpp
  src/mat5.cpp
)
add_library(bmds::demonstrations ALIAS bmds_demonstrations)
target_include_directories(bmds_demonstrations PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bmds_demonstrations PUBLIC bmds::model Eigen3::Eigen
                      PRIVATE bmds::warnings ZLIB::ZLIB)
target_compile_features(bmds_demonstrations PUBLIC cxx_std_17)

add_library(bmds_trainer STATIC
  src/accuracy.cpp
  src/chain_layout.cpp
  src/check_set.cpp
  src/convergence.cpp
  src/density_table.cpp
  src/example_demonstrations.cpp
  src/gaussian_fit.cpp
  src/lyapunov.cpp
  src/initial_model.cpp
  src/merge_step.cpp
  src/mixture.cpp
  src/mixture_builder.cpp
  src/parameters.cpp
  src/patterns.cpp
  src/preprocess.cpp
  src/repair.cpp
  src/restart.cpp
  src/stability.cpp
  src/train.cpp
  src/band_selection.cpp
  src/training_report.cpp
  src/validation.cpp
  src/write_demonstrations_csv.cpp
)
add_library(bmds::trainer ALIAS bmds_trainer)
target_include_directories(bmds_trainer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# PUBLIC bmds::deterministic: every translation unit of a binary must see the same Eigen
# configuration (EIGEN_DONT_VECTORIZE changes Eigen's aligned allocation, so mixing them frees
# with the wrong allocator), and the trainer must evaluate the model with the same arithmetic as
# the deterministic generated build it certifies.
target_link_libraries(bmds_trainer
  PUBLIC bmds::demonstrations bmds::model bmds::runtime bmds::deterministic Eigen3::Eigen
  PRIVATE bmds::warnings Threads::Threads)
target_compile_features(bmds_trainer PUBLIC cxx_std_17)
