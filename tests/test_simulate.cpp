// simulate() integrates its starts on several threads: its result must not depend on how many,
// with and without stop_at_failure, failures included. Control: a different Euler step changes
// the result, so the comparison sees what the integration does.
#include <catch2/catch.hpp>

#include "bmds/trainer/convergence.hpp"
#include "support/example_initial_model.hpp"

using namespace bmds::trainer;

namespace {

bool same(const ConvergenceResult& a, const ConvergenceResult& b) {
  return a.starts == b.starts && a.converged == b.converged && a.slowest_s == b.slowest_s &&
         a.domain_switches == b.domain_switches && a.failed == b.failed &&
         a.failed_ends == b.failed_ends;
}

}  // namespace

TEST_CASE("simulate gives the same result on 1, 2 or 5 threads, with failures, stopping or not") {
  const bmds::test::ExampleInitialModel example;
  const std::vector<Eigen::VectorXd> starts = convergence_starts(example.pre, example.params, 7);
  REQUIRE(starts.size() > 100);
  IntegrationSettings settings =
      integration_settings(example.initial.model, example.pre, example.params);
  settings.max_time_s = example.pre.max_duration;  // the starts far out do not arrive in it
  for (const bool stop : {false, true}) {
    INFO("stop_at_failure " << stop);
    settings.threads = 1;
    const ConvergenceResult one = simulate(example.initial.model, starts, settings, stop);
    REQUIRE(!one.failed.empty());
    REQUIRE(one.converged > 0);
    for (const int threads : {2, 5}) {
      settings.threads = threads;
      CHECK(same(one, simulate(example.initial.model, starts, settings, stop)));
    }
    if (stop) CHECK(one.failed.size() == 1);
    IntegrationSettings other = settings;  // the control
    other.dt_s *= 0.9;
    CHECK_FALSE(same(one, simulate(example.initial.model, starts, other, stop)));
  }
}
