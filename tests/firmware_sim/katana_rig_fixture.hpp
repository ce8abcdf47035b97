// Shared set-up of the Katana cell for the firmware_sim tests: six servos, the controller
// following a linear attractor (a stand-in for a trained model), virtual time.
#pragma once

#include <cmath>

#include "bmds/firmware_sim/katana_setup.hpp"
#include "bmds/firmware_sim/velocity_fields.hpp"
#include "bmds/firmware_sim/virtual_rig.hpp"

namespace bmds::fw::test {

inline constexpr double kStart[katana::kJoints] = {0.8, 0.4, 1.2, 0.9, -0.3, 0.2};
inline constexpr double kTarget[katana::kJoints] = {-0.7, 0.7, 0.9, 1.1, 0.4, 0.5};

using Field = LinearAttractorField<katana::kJoints>;
using Rig = VirtualRig<katana::kJoints, Field>;

inline Field attractor(const double* target = kTarget, double gain_per_s = 1.5) {
  Field field;
  for (int j = 0; j < katana::kJoints; ++j) field.target_rad[j] = target[j];
  field.gain_per_s = gain_per_s;
  return field;
}

template <typename F = Field>
std::unique_ptr<VirtualRig<katana::kJoints, F>> make_rig(const F& field, std::uint64_t seed = 1,
                                                         std::size_t trace_capacity = 0,
                                                         const double* start = kStart) {
  ServoParams servos[katana::kJoints];
  for (int j = 0; j < katana::kJoints; ++j) servos[j] = servo_params(katana::kArm, j + 1, start[j]);
  RigOptions options;
  options.seed = seed;
  options.trace_capacity = trace_capacity;
  return std::make_unique<VirtualRig<katana::kJoints, F>>(options, servos,
                                                          controller_config(katana::kArm), field);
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
