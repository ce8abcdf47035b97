// ns per evaluation of Eq. 10 and per integration step for generated headers (d = 2, K = 8 and
// d = 6, K = 15; double and float) as a user's build gets them (user_controller.hpp: the calls
// live in a translation unit compiled with a user's flags), against the same models evaluated
// the common way (dense Eigen::MatrixXd, per-call inverse and determinant, linear-space
// densities: the test oracle). Built twice: bench_evaluate_deterministic (the README's board
// flags at -O2, and CMake's Release -O3) and bench_evaluate_fast (BMDS_BENCH_FLAVOUR says
// which). Prints the speed ratios and the common way's heap allocations per call. See
// benchmarks/README.md.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench_models.hpp"
#include "support/allocation_counter.hpp"
#include "support/dense_oracle.hpp"
#include "support/state_samples.hpp"
#include "user_controller.hpp"

namespace {

using bench::Build;

constexpr int kStateCount = 4096;  // cycled through, so branches see realistic variety

template <const auto& Model>
std::vector<bench::StateOf<Model>> states_for() {
  using Scalar = typename bench::ViewOf<Model>::Scalar;
  const auto model = bmds::model::read_model_file(bench::model_file(Model));
  std::vector<bench::StateOf<Model>> out;
  for (const auto& s : bmds::test::sample_states(model, kStateCount, 77, 1e30)) {
    bench::StateOf<Model> xi;
    for (int i = 0; i < bench::ViewOf<Model>::Dim; ++i) xi[i] = static_cast<Scalar>(s[i]);
    out.push_back(xi);
  }
  return out;
}

template <const auto& Model, Build B>
void BM_Evaluate(benchmark::State& state) {
  const auto states = states_for<Model>();
  std::size_t i = 0;
  for (auto _ : state) {
    auto e = bench::evaluate<B, Model>(states[i]);
    benchmark::DoNotOptimize(e);
    i = (i + 1) & (kStateCount - 1);
  }
}

template <const auto& Model, Build B>
void BM_IntegrateStep(benchmark::State& state) {
  const auto states = states_for<Model>();
  std::size_t i = 0;
  for (auto _ : state) {
    auto s = bench::integrate_step<B, Model>(states[i]);
    benchmark::DoNotOptimize(s);
    i = (i + 1) & (kStateCount - 1);
  }
}

template <const auto& Model, Build B>
void BM_EvaluateGmr(benchmark::State& state) {
  const auto states = states_for<Model>();
  std::size_t i = 0;
  for (auto _ : state) {
    auto e = bench::evaluate_gmr<B, Model>(states[i]);
    benchmark::DoNotOptimize(e);
    i = (i + 1) & (kStateCount - 1);
  }
}

template <const auto& Model>
void BM_CommonPattern(benchmark::State& state) {
  const auto model = bmds::model::read_model_file(bench::model_file(Model));
  std::vector<Eigen::VectorXd> states;
  for (const auto& s : bmds::test::sample_states(model, kStateCount, 77, 1e30)) states.push_back(s);
  std::size_t i = 0;
  bmds::test::start_counting_allocations();
  for (auto _ : state) {
    auto r = bmds::test::oracle_evaluate(model, states[i]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & (kStateCount - 1);
  }
  const long allocations = bmds::test::stop_counting_allocations();
  if (bmds::test::counts_malloc()) {  // Eigen allocates with malloc: operator new alone misses it
    state.counters["allocs_per_call"] =
        static_cast<double>(allocations) / static_cast<double>(state.iterations());
  }
}

// Captures the results to print the ratios at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& run : runs) {  // plain runs, or the median of repetitions
      if (run.run_type == Run::RT_Aggregate && run.aggregate_name != "median") continue;
      ns_[run.run_name.str()] = run.GetAdjustedCPUTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\n[%s build] speed-up of the generated header over the common MatrixXd way:\n",
                BMDS_BENCH_FLAVOUR);
    for (const auto& [name, ns] : ns_) {
      if (name.rfind("BM_Evaluate<", 0) != 0) continue;
      // "BM_Evaluate<chain6f::kModel, Build::kBoard>": the common way runs the double model.
      std::string model = name.substr(12, name.find("::") - 12);
      if (model.back() == 'f') model.pop_back();
      const std::string common = "BM_CommonPattern<" + model + "::kModel>";
      if (ns_.count(common) == 0) continue;
      std::printf("  %-50s %8.1f ns vs %9.1f ns (CPU time): %6.0fx\n", name.c_str(), ns,
                  ns_[common], ns_[common] / ns);
    }
  }

 private:
  std::map<std::string, double> ns_;
};

}  // namespace

// The rows of one user build: every model's evaluation and step, Eq. 7 on the double models.
#define BMDS_BENCH_ROWS(build)                                  \
  BENCHMARK_TEMPLATE(BM_Evaluate, chain2::kModel, build);       \
  BENCHMARK_TEMPLATE(BM_Evaluate, chain2f::kModel, build);      \
  BENCHMARK_TEMPLATE(BM_Evaluate, chain6::kModel, build);       \
  BENCHMARK_TEMPLATE(BM_Evaluate, chain6f::kModel, build);      \
  BENCHMARK_TEMPLATE(BM_IntegrateStep, chain2::kModel, build);  \
  BENCHMARK_TEMPLATE(BM_IntegrateStep, chain2f::kModel, build); \
  BENCHMARK_TEMPLATE(BM_IntegrateStep, chain6::kModel, build);  \
  BENCHMARK_TEMPLATE(BM_IntegrateStep, chain6f::kModel, build); \
  BENCHMARK_TEMPLATE(BM_EvaluateGmr, chain2::kModel, build);    \
  BENCHMARK_TEMPLATE(BM_EvaluateGmr, chain6::kModel, build)
#ifdef BMDS_BENCH_USER_MODEL
#define BMDS_BENCH_USER_ROWS(build)                          \
  BENCHMARK_TEMPLATE(BM_Evaluate, user::kModel, build);      \
  BENCHMARK_TEMPLATE(BM_Evaluate, userf::kModel, build);     \
  BENCHMARK_TEMPLATE(BM_IntegrateStep, user::kModel, build); \
  BENCHMARK_TEMPLATE(BM_IntegrateStep, userf::kModel, build)
#else
#define BMDS_BENCH_USER_ROWS(build) static_assert(true)
#endif

#ifdef BMDS_BENCH_FAST
BMDS_BENCH_ROWS(Build::kFast);
BMDS_BENCH_USER_ROWS(Build::kFast);
#else
BMDS_BENCH_ROWS(Build::kBoard);
BMDS_BENCH_USER_ROWS(Build::kBoard);
BMDS_BENCH_ROWS(Build::kRelease);
BMDS_BENCH_USER_ROWS(Build::kRelease);
#endif
BENCHMARK_TEMPLATE(BM_CommonPattern, chain2::kModel);
BENCHMARK_TEMPLATE(BM_CommonPattern, chain6::kModel);
#ifdef BMDS_BENCH_USER_MODEL
BENCHMARK_TEMPLATE(BM_CommonPattern, user::kModel);
#endif

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
