// The models the benchmarks run: the committed generated headers (tests/golden, checked
// against the generator by test_codegen's drift test) and their model files.
#pragma once

#include <string>

#include "chain_d2_k8_double.hpp"
#include "chain_d2_k8_float.hpp"
#include "chain_d6_k15_double.hpp"
#include "chain_d6_k15_float.hpp"

namespace bench {

inline std::string model_file(int dim) {
  return std::string(BMDS_TEST_DATA_DIR) + (dim == 2 ? "/chain_d2_k8.json" : "/chain_d6_k15.json");
}

}  // namespace bench
