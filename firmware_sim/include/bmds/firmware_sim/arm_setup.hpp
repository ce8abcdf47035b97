// One description of a simulated arm's joints, from which its servo nodes and its controller's
// limits follow by one rule. The Katana-like arm (katana_setup.hpp) and the Hoap-3-like arm
// (hoap3_setup.hpp) are two data sets of it.
#pragma once

#include <cstdint>

#include "bmds/firmware_sim/joint_controller.hpp"
#include "bmds/firmware_sim/servo_node.hpp"

namespace bmds::fw {

/// Per joint (arrays of N): the servo's mechanics and the joint's limits.
template <int N>
struct ArmDescription {
  const double (&inertia_kgm2)[N];     ///< joint side: link + reflected rotor inertia
  const double (&torque_limit_nm)[N];  ///< motor torque through the gearbox
  const double (&min_angle_rad)[N];    ///< hard stops
  const double (&max_angle_rad)[N];
  const double (&velocity_limit_rad_s)[N];  ///< the controller's; the servo allows 1.25 x it
  const double (&stop_deceleration_rad_s2)[N];
};

/// Servo node `node` (1..N) of `arm`, starting at `initial_angle_rad`. Real-time safe: yes.
template <int N>
ServoParams servo_params(const ArmDescription<N>& arm, int node,
                         double initial_angle_rad) noexcept {
  const int j = node - 1;
  const double inertia = arm.inertia_kgm2[j];
  const double torque = arm.torque_limit_nm[j];
  ServoParams p;
  p.node = node;
  p.inertia_kgm2 = inertia;
  p.viscous_nm_s_per_rad = 4.0 * inertia;
  p.coulomb_nm = 0.01 * torque;
  p.torque_limit_nm = torque;
  p.brake_torque_nm = 2.0 * torque;
  p.velocity_limit_rad_s = arm.velocity_limit_rad_s[j] * 1.25;  // the controller stays below
  p.min_angle_rad = arm.min_angle_rad[j];
  p.max_angle_rad = arm.max_angle_rad[j];
  p.initial_angle_rad = initial_angle_rad;
  // Velocity loop tuned for ~300 rad/s bandwidth on the joint's inertia: kv = J w, ki = J w^2/4.
  const double w = 300.0;
  p.velocity_gain_nm_s_per_rad = inertia * w;
  p.velocity_integral_nm_per_rad = inertia * w * w / 4.0;
  p.position_gain_per_s = 40.0;
  return p;
}

/// The controller's limits for `arm` at `period_us`. Real-time safe: yes.
template <int N>
ControllerConfig<N> controller_config(const ArmDescription<N>& arm,
                                      std::uint32_t period_us = 1000) noexcept {
  ControllerConfig<N> c;
  c.period_us = period_us;
  c.compute_offset_us = period_us * 3 / 4;  // every node's FEEDBACK and a heartbeat fit before
  c.feedback_timeout_us = 3 * period_us;
  for (int j = 0; j < N; ++j) {
    c.min_angle_rad[j] = arm.min_angle_rad[j];
    c.max_angle_rad[j] = arm.max_angle_rad[j];
    c.velocity_limit_rad_s[j] = arm.velocity_limit_rad_s[j];
    c.stop_deceleration_rad_s2[j] = arm.stop_deceleration_rad_s2[j];
    // A shove can drive a joint beyond its servo's speed limit, not beyond 4x it.
    c.max_plausible_speed_rad_s[j] = 4.0 * arm.velocity_limit_rad_s[j];
  }
  return c;
}

}  // namespace bmds::fw
