// What a robot feels of the field: the largest joint acceleration the controller commands, as
// the change of a joint's COMMAND velocity from one COMMAND to the next over the virtual time
// between them. A jump of the field (D's edge, a plane) shows up here as a spike of |f jump| / dt.
#pragma once

#include <cmath>
#include <cstdint>

namespace bmds::fw {

template <int N>
class CommandedAcceleration {
 public:
  /// Call after every tick. `excluded`: the change is counted in largest_overall() only (a push
  /// moves the joint under the controller, which then follows: not the field's continuity).
  /// Counting starts after the first COMMAND that moves a joint: the step from rest to f(start)
  /// is the field's value, not its continuity. Real-time safe: yes.
  template <typename Controller>
  void observe(const Controller& controller, std::uint64_t now_us, bool excluded) noexcept {
    const std::uint64_t sent = controller.stats().commands_sent;
    if (sent == commands_seen_) return;
    double velocity[N];
    for (int j = 0; j < N; ++j) velocity[j] = controller.commanded_velocity_rad_s(j);
    if (moving_ && now_us > previous_us_) {
      const double dt_s = static_cast<double>(now_us - previous_us_) * 1e-6;
      for (int j = 0; j < N; ++j) {
        const double a = std::fabs(velocity[j] - previous_[j]) / dt_s;
        largest_overall_ = std::fmax(largest_overall_, a);
        if (!excluded) largest_ = std::fmax(largest_, a);
      }
    }
    for (int j = 0; j < N; ++j) {
      previous_[j] = velocity[j];
      moving_ = moving_ || velocity[j] != 0.0;
    }
    previous_us_ = now_us;
    commands_seen_ = sent;
  }

  /// Largest |commanded acceleration| of any joint outside the excluded windows [rad/s^2].
  double largest() const noexcept { return largest_; }
  /// The same over the whole run.
  double largest_overall() const noexcept { return largest_overall_; }

 private:
  double previous_[N] = {};
  std::uint64_t previous_us_ = 0;
  std::uint64_t commands_seen_ = 0;
  bool moving_ = false;
  double largest_ = 0, largest_overall_ = 0;
};

}  // namespace bmds::fw
