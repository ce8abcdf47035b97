// Shared set-up of the Katana cell for the firmware_sim tests: six servos, the controller
// following a linear attractor (a one-Gaussian model, the stand-in for a trained one, stepped
// by the runtime like any model), virtual time.
#pragma once

#include <cmath>

#include "bmds/firmware_sim/katana_setup.hpp"
#include "bmds/firmware_sim/linear_attractor.hpp"
#include "bmds/firmware_sim/virtual_rig.hpp"

namespace bmds::fw::test {

inline constexpr double kStart[katana::kJoints] = {0.8, 0.4, 1.2, 0.9, -0.3, 0.2};
inline constexpr double kTarget[katana::kJoints] = {-0.7, 0.7, 0.9, 1.1, 0.4, 0.5};

using Attractor = LinearAttractorModel<katana::kJoints>;
using Rig = VirtualRig<katana::kJoints, Attractor>;

inline Attractor attractor(const double* target = kTarget, double gain_per_s = 1.5) {
  return Attractor(target, gain_per_s);
}

template <typename View = Attractor>
std::unique_ptr<VirtualRig<katana::kJoints, View>> make_rig(const View& model,
                                                            std::uint64_t seed = 1,
                                                            std::size_t trace_capacity = 0,
                                                            const double* start = kStart) {
  ServoParams servos[katana::kJoints];
  for (int j = 0; j < katana::kJoints; ++j) servos[j] = servo_params(katana::kArm, j + 1, start[j]);
  RigOptions options;
  options.seed = seed;
  options.trace_capacity = trace_capacity;
  return std::make_unique<VirtualRig<katana::kJoints, View>>(
      options, servos, controller_config(katana::kArm), model);
}

template <typename R>
double max_error(const R& rig, const double* target = kTarget) {
  double q[katana::kJoints];
  rig.angles(q);
  double worst = 0.0;
  for (int j = 0; j < katana::kJoints; ++j) worst = std::fmax(worst, std::fabs(q[j] - target[j]));
  return worst;
}

}  // namespace bmds::fw::test
