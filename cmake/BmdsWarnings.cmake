# Strict warnings for the project's own targets (never global flags).
add_library(bmds_warnings INTERFACE)
add_library(bmds::warnings ALIAS bmds_warnings)
target_compile_options(bmds_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Wcast-align -Wunused -Woverloaded-virtual
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
  # GCC 12 at -O3 flags the unused tail of Eigen's fixed-capacity dynamic vectors as
  # "maybe uninitialized" (loops run to the runtime dimension): a known false positive.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
if(BMDS_WERROR)
  target_compile_options(bmds_warnings INTERFACE -Werror)
endif()

# Determinism flags for code that must give the same bits on every target
# (docs/determinism.md): no FP contraction into FMA, no Eigen vectorization.
add_library(bmds_deterministic INTERFACE)
add_library(bmds::deterministic ALIAS bmds_deterministic)
target_compile_options(bmds_deterministic INTERFACE -ffp-contract=off -fno-fast-math)
target_compile_definitions(bmds_deterministic INTERFACE EIGEN_DONT_VECTORIZE)
