// Eigen's own allocation guard (EIGEN_RUNTIME_NO_MALLOC, active only without NDEBUG: this
// target is compiled with -UNDEBUG). With `--allocate` the program allocates a dynamic matrix
// while the guard is on: Eigen's assertion must abort it (the positive control, WILL_FAIL).
#define EIGEN_RUNTIME_NO_MALLOC
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "bmds/runtime/stepper.hpp"
#include "chain_d2_k8_double.hpp"
#include "chain_d6_k15_float.hpp"

#ifdef NDEBUG
#error "this test needs assertions: compile it without NDEBUG"
#endif

int main(int argc, char** argv) {
  const bool allocate = argc > 1 && std::strcmp(argv[1], "--allocate") == 0;
  bmds::StepperConfig<float> config;
  bmds::Stepper<chain6f::View> stepper(chain6f::kModel, config);
  chain6f::State xf;
  for (int i = 0; i < 6; ++i) xf[i] = chain6f::kTarget[i] + chain6f::kMuX[10 * 6 + i];
  stepper.reset(xf, 0);
  Eigen::internal::set_is_malloc_allowed(false);
  chain2::State xi(chain2::kTarget[0] + 0.7, chain2::kTarget[1] + 0.3);
  double sum = 0;
  for (int n = 0; n < 100000; ++n) {
    const auto s = chain2::integrate_step(xi, 1e-3, 0.5);
    xi = s.next;
    if (n % 1000 == 0) xi[0] += 0.2;
    xf = stepper.step(1000 * (n + 1), xf).setpoint;
    sum += s.evaluation.velocity[0] + bmds::evaluate_gmr(chain2::kModel, xi).velocity[1];
  }
  if (allocate) {
    // The assertion aborts; exit normally with 3 so ctest sees a failure, not a crash.
    std::signal(SIGABRT, [](int) { std::_Exit(3); });
    Eigen::MatrixXd m(16, 16);  // must trip eigen_assert(is_malloc_allowed())
    m.setZero();
    sum += m(0, 0);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  std::printf("no Eigen allocation in 10^5 steps (checksum %g)\n", sum);
  return sum == sum ? 0 : 1;
}
