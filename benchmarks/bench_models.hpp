// The models the benchmarks run: the committed generated headers (tests/golden, checked
// against the generator by test_codegen's drift test) and their model files.
#pragma once

#include <string>
#include <type_traits>

#include "chain_d2_k8_double.hpp"
#include "chain_d2_k8_float.hpp"
#include "chain_d6_k15_double.hpp"
#include "chain_d6_k15_float.hpp"
#ifdef BMDS_BENCH_USER_MODEL  // -DBMDS_BENCH_MODEL=path/to/model.json at configure time
#include "user_model.hpp"
#include "userf_model.hpp"
#endif

namespace bench {

/// The model file behind a generated model, found by its size.
template <typename View>
inline std::string model_file([[maybe_unused]] const View& model) {
#ifdef BMDS_BENCH_USER_MODEL
  if constexpr (std::is_same_v<View, user::View>) {
    if (&model == &user::kModel) return BMDS_BENCH_USER_MODEL;
  } else if constexpr (std::is_same_v<View, userf::View>) {
    if (&model == &userf::kModel) return BMDS_BENCH_USER_MODEL;
  }
#endif
  return std::string(BMDS_TEST_DATA_DIR) +
         (View::Dim == 2 ? "/chain_d2_k8.json" : "/chain_d6_k15.json");
}

}  // namespace bench
