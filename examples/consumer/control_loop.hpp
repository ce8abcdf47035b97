// The consumer's 1 kHz control loop over a generated model: bmds::Stepper fed with what a
// perfect position servo measures (the setpoint it was given one period earlier), on a virtual
// clock. It fingerprints every period's output (bmds::Fnv1a64 over the bits), so two builds
// can be compared bit for bit: the in-tree firmware example (toolchains/firmware_example) runs
// this very loop on the same model and prints the same lines.
// run_loop: real-time safe: yes (no heap, no exceptions, no I/O). print_loop: printf.
#pragma once

#include <cinttypes>
#include <cstdint>
#include <cstdio>

#include "bmds/runtime/fingerprint.hpp"
#include "bmds/runtime/stepper.hpp"

namespace consumer {

inline constexpr std::int64_t kPeriodUs = 1000;  // 1 kHz
inline constexpr int kPeriods = 5000;            // 5 s: well into convergence

template <typename View>
struct LoopResult {
  std::uint64_t fingerprint = 0;
  std::uint64_t late_steps = 0;
  std::uint64_t rejected_steps = 0;
  bmds::StateVector<typename View::Scalar, View::Dim> final_state;
};

/// The start of the motion: the mean of G^K, the Gaussian farthest from the target.
template <typename View>
bmds::StateVector<typename View::Scalar, View::Dim> start_state(const View& model) noexcept {
  bmds::StateVector<typename View::Scalar, View::Dim> xi;
  const int last = model.num_gaussians - 1;
  for (int i = 0; i < View::Dim; ++i) {
    xi[i] = model.target[i] + model.mu_x[last * View::Dim + i];
  }
  return xi;
}

/// kPeriods periods of the loop from start_state(model); max_speed_per_s = 0: no speed limit.
template <typename View>
LoopResult<View> run_loop(const View& model, typename View::Scalar max_speed_per_s) noexcept {
  bmds::StepperConfig<typename View::Scalar> config;
  config.period_us = kPeriodUs;
  config.max_speed_per_s = max_speed_per_s;
  bmds::Stepper<View> stepper(model, config);
  auto measured = start_state(model);
  stepper.reset(measured, 0);
  bmds::Fnv1a64 hash;
  for (int n = 1; n <= kPeriods; ++n) {
    const auto out = stepper.step(n * kPeriodUs, measured);
    for (int i = 0; i < View::Dim; ++i) {
      hash.add_bits(out.setpoint[i]);
      hash.add_bits(out.velocity[i]);
    }
    hash.add_byte(static_cast<std::uint8_t>(out.region));
    hash.add_byte(out.in_domain ? 1 : 0);
    hash.add_byte(out.speed_limited ? 1 : 0);
    hash.add_byte(static_cast<std::uint8_t>(out.status));
    measured = out.setpoint;
  }
  LoopResult<View> result;
  result.fingerprint = hash.value();
  result.late_steps = stepper.late_steps();
  result.rejected_steps = stepper.rejected_steps();
  result.final_state = measured;
  return result;
}

/// Runs the loop without and with a speed limit and prints one line each: the fingerprint and
/// the final state in hex-float (exact). Returns the number of rejected steps (0 expected).
template <typename View>
int print_loop(const View& model) {
  using Scalar = typename View::Scalar;
  int rejected = 0;
  for (int limited = 0; limited < 2; ++limited) {
    const auto r = run_loop(model, limited ? Scalar(0.5) : Scalar(0));
    std::printf("1 kHz loop d=%d K=%d %s%s periods=%d late=%u rejected=%u fnv1a64=%016" PRIx64
                " final=",
                View::Dim, model.num_gaussians, sizeof(Scalar) == 4 ? "float" : "double",
                limited ? " limited" : "", kPeriods, static_cast<unsigned>(r.late_steps),
                static_cast<unsigned>(r.rejected_steps), r.fingerprint);
    for (int i = 0; i < View::Dim; ++i) {
      std::printf(" %a", static_cast<double>(r.final_state[i]));  // exact: float -> double
    }
    std::printf("\n");
    rejected += static_cast<int>(r.rejected_steps);
  }
  return rejected;
}

}  // namespace consumer
