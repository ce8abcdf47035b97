# Benchmark and verification (offline, may allocate, may throw): the baselines of Table I, the
# metrics, the stability verifier, the benchmark driver and the plots.
add_library(bmds_evaluation STATIC
  src/motion_model.cpp
  src/metrics.cpp
  src/lasa.cpp
  src/bm_model.cpp
  src/bm_trainer.cpp
  src/gmr_em.cpp
  src/verifier.cpp
  src/field_metrics.cpp
  src/lwpr.cpp
  src/dmp.cpp
  src/benchmark.cpp
  src/benchmark_report.cpp
  src/plots.cpp
)
add_library(bmds::evaluation ALIAS bmds_evaluation)
target_include_directories(bmds_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bmds_evaluation
  PUBLIC bmds::trainer bmds::runtime Eigen3::Eigen
  PRIVATE bmds::warnings)
target_compile_features(bmds_evaluation PUBLIC cxx_std_17)
