// ns per evaluation of Eq. 10 and per integration step for generated headers (d = 2, K = 8 and
// d = 6, K = 15; double and float), against the same models evaluated the common way (dense
// Eigen::MatrixXd, per-call inverse and determinant, linear-space densities: the test oracle).
// Built twice: deterministic flags and fast flags (BMDS_BENCH_FLAVOUR says which). Prints the
// speed ratio and the common way's heap allocations per call. See benchmarks/README.md.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <new>
#include <string>
#include <vector>

#include "bench_models.hpp"
#include "support/dense_oracle.hpp"
#include "support/state_samples.hpp"

// Count heap allocations (to report the common way's allocations per call).
namespace {
std::atomic<long> g_allocations{0};
}
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
#ifdef BMDS_BENCH_COUNT_MALLOC
// Eigen allocates with malloc directly: count that too (glibc's real allocator underneath).
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

namespace {

constexpr int kStateCount = 4096;  // cycled through, so branches see realistic variety

template <const auto& Model, typename Scalar = typename std::decay_t<decltype(Model)>::Scalar,
          int Dim = std::decay_t<decltype(Model)>::Dim>
std::vector<bmds::StateVector<Scalar, Dim>> states_for() {
  const auto model = bmds::model::read_model_file(bench::model_file(Model));
  std::vector<bmds::StateVector<Scalar, Dim>> out;
  for (const auto& s : bmds::test::sample_states(model, kStateCount, 77, 1e30)) {
    bmds::StateVector<Scalar, Dim> xi;
    for (int i = 0; i < Dim; ++i) xi[i] = static_cast<Scalar>(s[i]);
    out.push_back(xi);
  }
  return out;
}

template <const auto& Model>
void BM_Evaluate(benchmark::State& state) {
  const auto states = states_for<Model>();
  std::size_t i = 0;
  for (auto _ : state) {
    auto e = bmds::evaluate(Model, states[i]);
    benchmark::DoNotOptimize(e);
    i = (i + 1) & (kStateCount - 1);
  }
}

template <const auto& Model>
void BM_IntegrateStep(benchmark::State& state) {
  using View = std::decay_t<decltype(Model)>;
  using Scalar = typename View::Scalar;
  const auto states = states_for<Model>();
  std::size_t i = 0;
  for (auto _ : state) {
    auto s = bmds::integrate_step(Model, states[i], Scalar(0.001), Scalar(0.5));
    benchmark::DoNotOptimize(s);
    i = (i + 1) & (kStateCount - 1);
  }
}

template <const auto& Model>
void BM_EvaluateGmr(benchmark::State& state) {
  const auto states = states_for<Model>();
  std::size_t i = 0;
  for (auto _ : state) {
    auto e = bmds::evaluate_gmr(Model, states[i]);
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
  const long before = g_allocations.load();
  for (auto _ : state) {
    auto r = bmds::test::oracle_evaluate(model, states[i]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & (kStateCount - 1);
  }
#ifdef BMDS_BENCH_COUNT_MALLOC  // (operator new alone would miss Eigen's malloc calls)
  state.counters["allocs_per_call"] =
      static_cast<double>(g_allocations.load() - before) / static_cast<double>(state.iterations());
#else
  (void)before;
#endif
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
    const std::pair<const char*, const char*> pairs[] = {
        {"BM_Evaluate<chain2::kModel>", "BM_CommonPattern<chain2::kModel>"},
        {"BM_Evaluate<chain2f::kModel>", "BM_CommonPattern<chain2::kModel>"},
        {"BM_Evaluate<chain6::kModel>", "BM_CommonPattern<chain6::kModel>"},
        {"BM_Evaluate<chain6f::kModel>", "BM_CommonPattern<chain6::kModel>"},
        {"BM_Evaluate<user::kModel>", "BM_CommonPattern<user::kModel>"},
        {"BM_Evaluate<userf::kModel>", "BM_CommonPattern<user::kModel>"}};
    for (const auto& [ours, common] : pairs) {
      if (ns_.count(ours) && ns_.count(common)) {
        std::printf("  %-32s %8.1f ns vs %9.1f ns (CPU time): %6.0fx\n", ours, ns_[ours],
                    ns_[common], ns_[common] / ns_[ours]);
      }
    }
  }

 private:
  std::map<std::string, double> ns_;
};

}  // namespace

BENCHMARK_TEMPLATE(BM_Evaluate, chain2::kModel);
BENCHMARK_TEMPLATE(BM_Evaluate, chain2f::kModel);
BENCHMARK_TEMPLATE(BM_Evaluate, chain6::kModel);
BENCHMARK_TEMPLATE(BM_Evaluate, chain6f::kModel);
BENCHMARK_TEMPLATE(BM_IntegrateStep, chain2::kModel);
BENCHMARK_TEMPLATE(BM_IntegrateStep, chain2f::kModel);
BENCHMARK_TEMPLATE(BM_IntegrateStep, chain6::kModel);
BENCHMARK_TEMPLATE(BM_IntegrateStep, chain6f::kModel);
BENCHMARK_TEMPLATE(BM_EvaluateGmr, chain2::kModel);
BENCHMARK_TEMPLATE(BM_EvaluateGmr, chain6::kModel);
BENCHMARK_TEMPLATE(BM_CommonPattern, chain2::kModel);
BENCHMARK_TEMPLATE(BM_CommonPattern, chain6::kModel);
#ifdef BMDS_BENCH_USER_MODEL
BENCHMARK_TEMPLATE(BM_Evaluate, user::kModel);
BENCHMARK_TEMPLATE(BM_Evaluate, userf::kModel);
BENCHMARK_TEMPLATE(BM_IntegrateStep, user::kModel);
BENCHMARK_TEMPLATE(BM_IntegrateStep, userf::kModel);
BENCHMARK_TEMPLATE(BM_CommonPattern, user::kModel);
#endif

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
