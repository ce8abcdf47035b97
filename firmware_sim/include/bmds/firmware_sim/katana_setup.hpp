// The simulated Katana-like arm (katana_arm.hpp) as an ArmDescription: its servos and its
// controller's limits, shared by the tests, the virtual-bus scenario and the SocketCAN programs.
#pragma once

#include "bmds/firmware_sim/arm_setup.hpp"
#include "bmds/firmware_sim/katana_arm.hpp"

namespace bmds::fw::katana {

// Joint-side inertia and torque limits shrink towards the wrist.
inline constexpr double kInertiaKgm2[kJoints] = {0.08, 0.10, 0.05, 0.02, 0.01, 0.005};
inline constexpr double kTorqueLimitNm[kJoints] = {12.0, 15.0, 8.0, 4.0, 2.0, 1.0};

inline constexpr ArmDescription<kJoints> kArm{kInertiaKgm2,       kTorqueLimitNm,
                                              kMinAngleRad,       kMaxAngleRad,
                                              kVelocityLimitRadS, kStopDecelerationRadS2};

}  // namespace bmds::fw::katana
