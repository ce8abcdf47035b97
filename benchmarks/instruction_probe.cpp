// Evaluates Eq. 10 once per state between callgrind client requests, so that
// benchmarks/instructions.sh can count the instructions of each evaluation separately, through
// the same user-build objects that bench_evaluate_deterministic times (user_controller.hpp).
// Usage (under valgrind --tool=callgrind --collect-atstart=no): instruction_probe MODEL BUILD
// [N] with MODEL one of chain2, chain2f, chain6, chain6f and BUILD board or release.
#include <valgrind/callgrind.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_models.hpp"
#include "support/state_samples.hpp"
#include "user_controller.hpp"

namespace {

template <const auto& Model, bench::Build B>
int run(int count) {
  using View = std::decay_t<decltype(Model)>;
  using Scalar = typename View::Scalar;
  const auto file = bmds::model::read_model_file(bench::model_file(Model));
  const auto samples = bmds::test::sample_states(file, count, 99, 1e30);
  std::vector<bmds::StateVector<Scalar, View::Dim>> states;
  for (const auto& s : samples) {
    bmds::StateVector<Scalar, View::Dim> xi;
    for (int i = 0; i < View::Dim; ++i) xi[i] = static_cast<Scalar>(s[i]);
    states.push_back(xi);
  }
  double sink = 0;
  bench::evaluate<B, Model>(states[1]);  // warm-up: lazy binding etc. outside the measurement
  for (const auto& xi : states) {
    CALLGRIND_ZERO_STATS;
    CALLGRIND_TOGGLE_COLLECT;  // on: collection is off at start (--collect-atstart=no)
    const auto e = bench::evaluate<B, Model>(xi);
    CALLGRIND_TOGGLE_COLLECT;  // off
    CALLGRIND_DUMP_STATS;
    sink += static_cast<double>(e.velocity[0]) + e.region;
  }
  std::printf("%g\n", sink);
  return 0;
}

template <const auto& Model>
int run(const std::string& build, int count) {
  if (build == "board") return run<Model, bench::Build::kBoard>(count);
  if (build == "release") return run<Model, bench::Build::kRelease>(count);
  std::fprintf(stderr, "unknown build %s (board or release)\n", build.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: instruction_probe chain2|chain2f|chain6|chain6f board|release [N]\n");
    return 2;
  }
  const std::string name = argv[1], build = argv[2];
  const int count = argc > 3 ? std::atoi(argv[3]) : 200;
  if (name == "chain2") return run<chain2::kModel>(build, count);
  if (name == "chain2f") return run<chain2f::kModel>(build, count);
  if (name == "chain6") return run<chain6::kModel>(build, count);
  if (name == "chain6f") return run<chain6f::kModel>(build, count);
#ifdef BMDS_BENCH_USER_MODEL
  if (name == "user") return run<user::kModel>(build, count);
  if (name == "userf") return run<userf::kModel>(build, count);
#endif
  std::fprintf(stderr, "unknown model %s\n", name.c_str());
  return 2;
}
