// Hand-made model files for tests and benchmarks, independent of the trainer.
#pragma once

#include <cstdint>

#include "bmds/model/model_file.hpp"

namespace bmds::test {

/// A chain of K Gaussians from the target (G^1 at 0) out along a gently curved path in d
/// dimensions, with A^k = -a_k I (+ a skew part on G^1), Svx = A Sxx, B^1 constructed as the
/// trainer does (f(0) = 0): a model that passes every check of bmds codegen, Theorem 1 (b) and
/// (c) included. Deterministic for a given seed.
model::ModelFile make_chain_model(int dim, int num_gaussians, std::uint64_t seed);

/// K Gaussians with random SPD covariances, random A^k and v^k around a random chain: valid
/// structure, (a) and (e), but no stability by design (for equivalence tests that should
/// exercise every code path, not for shipping).
model::ModelFile make_random_model(int dim, int num_gaussians, std::uint64_t seed);

}  // namespace bmds::test
