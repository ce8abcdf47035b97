// Servo and controller parameters of the simulated Katana-like arm (katana_arm.hpp), shared by
// the tests, the virtual-bus scenario and the SocketCAN programs.
#pragma once

#include "bmds/firmware_sim/joint_controller.hpp"
#include "bmds/firmware_sim/katana_arm.hpp"
#include "bmds/firmware_sim/servo_node.hpp"

namespace bmds::fw::katana {

/// Servo node `node` (1..6) starting at `initial_angle_rad`. Real-time safe: yes.
ServoParams servo_params(int node, double initial_angle_rad) noexcept;

/// The controller's limits for this arm at `period_us`. Real-time safe: yes.
ControllerConfig<kJoints> controller_config(std::uint32_t period_us = 1000) noexcept;

}  // namespace bmds::fw::katana
