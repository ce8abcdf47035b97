// What a user writes against a generated header: a 1 kHz loop that streams setpoints. Built
// with -std=c++17 -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Werror and no project
// warning target: the header must be clean under a stranger's flags.
#include <cstdio>

#include "angle_model.hpp"  // bm_add_model(TARGET ... MODEL ... SCALAR float NAME angle)
#include "bmds/runtime/stepper.hpp"

int main() {
  bmds::StepperConfig<angle::Scalar> config;
  config.period_us = 1000;
  config.max_speed_per_s = 0.5f;
  bmds::Stepper<angle::View> stepper(angle::kModel, config);

  angle::State xi;
  for (int i = 0; i < angle::kDim; ++i) {
    xi[i] = angle::kTarget[i] + angle::kMuX[(angle::kNumGaussians - 1) * angle::kDim + i];
  }
  stepper.reset(xi, 0);
  for (long now_us = 1000; now_us <= 10'000'000; now_us += 1000) {
    const auto out = stepper.step(now_us, xi);  // here: a perfect servo reaches the setpoint
    if (out.status != bmds::StepStatus::kOk) return 1;
    xi = out.setpoint;
  }
  angle::Scalar distance = 0;
  for (int i = 0; i < angle::kDim; ++i) {
    const angle::Scalar e = xi[i] - angle::kTarget[i];
    distance += e * e;
  }
  std::printf("model %s: |xi - xi*|^2 = %g after 10 s\n", angle::kModelSha256,
              static_cast<double>(distance));
  return distance < 1e-6f ? 0 : 1;
}
