// The runtime and generated headers compile and work with -fno-exceptions -fno-rtti (this
// target's flags). No Catch2 here (it needs exceptions): a failed check returns 1.
#include <cmath>
#include <cstdio>

#include "bmds/runtime/stepper.hpp"
#include "chain_d2_k8_double.hpp"
#include "chain_d6_k15_float.hpp"

#if defined(__cpp_exceptions) || defined(__GXX_RTTI)
#error "compile this test with -fno-exceptions -fno-rtti"
#endif

namespace {
int failures = 0;
void check(bool ok, const char* what) {
  if (!ok) {
    std::printf("FAILED: %s\n", what);
    ++failures;
  }
}
}  // namespace

int main() {
  const chain2::State target(chain2::kTarget[0], chain2::kTarget[1]);
  check(chain2::evaluate(target).velocity.isZero(0.0), "f(target) = 0");
  const chain2::State nan_state(std::nan(""), 0.0);
  check(chain2::evaluate(nan_state).status == bmds::Status::kNonFiniteState, "NaN refused");
  chain6f::State xf;
  for (int i = 0; i < 6; ++i) xf[i] = chain6f::kTarget[i] + chain6f::kMuX[14 * 6 + i];
  bmds::Stepper<chain6f::View> stepper(chain6f::kModel, bmds::StepperConfig<float>{});
  stepper.reset(xf, 0);
  for (int n = 1; n <= 20000; ++n) xf = stepper.step(1000 * n, xf).setpoint;
  float distance = 0;
  for (int i = 0; i < 6; ++i) distance += std::abs(xf[i] - chain6f::kTarget[i]);
  check(distance < 1e-3f, "the 6-D float model reaches its target in 20 s");
  check(stepper.rejected_steps() == 0, "no rejected steps");
  std::printf("%s\n", failures == 0 ? "ok" : "failed");
  return failures == 0 ? 0 : 1;
}
