// A passive bus listener that checks every COMMAND on the wire against the joint limits: the
// tests' and tools' proof that nothing unsafe was ever commanded.
#pragma once

#include <cstdint>

#include "bmds/firmware_sim/can_port.hpp"
#include "bmds/firmware_sim/protocol.hpp"

namespace bmds::fw {

class CommandMonitor {
 public:
  /// Limits of joints 1..joints [rad]. Real-time safe: yes.
  CommandMonitor(CanPort& port, int joints, const double* min_angle_rad,
                 const double* max_angle_rad, const double* velocity_limit_rad_s) noexcept
      : port_(port), joints_(joints) {
    for (int j = 0; j < joints && j < kMaxJoints; ++j) {
      min_[j] = min_angle_rad[j];
      max_[j] = max_angle_rad[j];
      vmax_[j] = velocity_limit_rad_s[j];
    }
  }
  /// Reads everything the port received so far. Real-time safe: yes.
  void poll() noexcept {
    RxFrame rx;
    while (port_.receive(rx)) {
      CommandMsg cmd;
      if (rx.frame.error || rx.frame.id != kCommandId) continue;
      if (decode(rx.frame, cmd) != DecodeStatus::kOk) continue;  // the servos reject it too
      ++commands_;
      for (int j = 0; j < joints_; ++j) {
        const double p = cmd.position_urad[j] * kPositionUnitRad;
        const double v = cmd.velocity_mrad_s[j] * kVelocityUnitRadS;
        // One LSB of tolerance for the fixed-point rounding of a clamped value.
        if (p < min_[j] - kPositionUnitRad || p > max_[j] + kPositionUnitRad ||
            v < -vmax_[j] - kVelocityUnitRadS || v > vmax_[j] + kVelocityUnitRadS)
          ++violations_;
      }
    }
  }
  std::uint64_t commands() const { return commands_; }
  std::uint64_t violations() const { return violations_; }

 private:
  CanPort& port_;
  int joints_;
  double min_[kMaxJoints] = {}, max_[kMaxJoints] = {}, vmax_[kMaxJoints] = {};
  std::uint64_t commands_ = 0, violations_ = 0;
};

}  // namespace bmds::fw
