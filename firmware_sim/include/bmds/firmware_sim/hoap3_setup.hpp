// The simulated Hoap-3-like arm (hoap3_arm.hpp) as an ArmDescription: four joint nodes on the
// same bus protocol as the Katana-like arm, smaller servos.
#pragma once

#include "bmds/firmware_sim/arm_setup.hpp"
#include "bmds/firmware_sim/hoap3_arm.hpp"

namespace bmds::fw::hoap3 {

// Joint-side inertia and torque limits of small humanoid servos.
inline constexpr double kInertiaKgm2[kJoints] = {0.02, 0.015, 0.004, 0.006};
inline constexpr double kTorqueLimitNm[kJoints] = {3.0, 3.0, 1.0, 1.5};
inline constexpr double kVelocityLimitRadS[kJoints] = {1.5, 1.5, 2.0, 2.0};
inline constexpr double kStopDecelerationRadS2[kJoints] = {4.0, 4.0, 6.0, 6.0};

inline constexpr ArmDescription<kJoints> kArm{kInertiaKgm2,       kTorqueLimitNm,
                                              kMinAngleRad,       kMaxAngleRad,
                                              kVelocityLimitRadS, kStopDecelerationRadS2};

}  // namespace bmds::fw::hoap3
