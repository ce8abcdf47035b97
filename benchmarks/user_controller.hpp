// The evaluations the benchmark times, as a user's controller translation unit contains them:
// defined in user_controller.cpp, which includes the generated headers and is compiled with the
// flags of a user's build (benchmarks/CMakeLists.txt), one kind of call per translation unit,
// so that each model is used from one place, as in a controller's step function. The benchmark
// calls them across the translation-unit boundary (no LTO): it times the code a user's build
// contains, not code the compiler specialised for the benchmark's own loop.
#pragma once

#include <type_traits>

#include "bmds/runtime/integrate.hpp"
#include "chain_d2_k8_double.hpp"
#include "chain_d2_k8_float.hpp"
#include "chain_d6_k15_double.hpp"
#include "chain_d6_k15_float.hpp"
#ifdef BMDS_BENCH_USER_MODEL  // -DBMDS_BENCH_MODEL=path/to/model.json at configure time
#include "user_model.hpp"
#include "userf_model.hpp"
#endif

namespace bench {

/// The user builds the benchmark reports.
enum class Build {
  kBoard,    ///< README's controller flags: -O2 -ffp-contract=off -DEIGEN_DONT_VECTORIZE ...
  kRelease,  ///< the same at CMake's Release -O3 (bm_add_model + bmds::deterministic)
  kFast,     ///< -O3 -march=x86-64-v3 -ffp-contract=fast (not bit-identical)
};

template <const auto& Model>
using ViewOf = std::decay_t<decltype(Model)>;
template <const auto& Model>
using StateOf = bmds::StateVector<typename ViewOf<Model>::Scalar, ViewOf<Model>::Dim>;
template <const auto& Model>
using EvaluationOf = bmds::Evaluation<typename ViewOf<Model>::Scalar, ViewOf<Model>::Dim>;
template <const auto& Model>
using StepOf = bmds::IntegrationStep<typename ViewOf<Model>::Scalar, ViewOf<Model>::Dim>;

/// bmds::evaluate(Model, xi) (Eq. 10).
template <Build B, const auto& Model>
EvaluationOf<Model> evaluate(const StateOf<Model>& xi) noexcept;

/// bmds::integrate_step(Model, xi, 0.001 s, 0.5 units/s): evaluation, speed limit, Euler.
template <Build B, const auto& Model>
StepOf<Model> integrate_step(const StateOf<Model>& xi) noexcept;

/// bmds::evaluate_gmr(Model, xi) (Eq. 7, for reference).
template <Build B, const auto& Model>
EvaluationOf<Model> evaluate_gmr(const StateOf<Model>& xi) noexcept;

}  // namespace bench
