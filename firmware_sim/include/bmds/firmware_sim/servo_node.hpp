// A simulated joint servo on the bus: the firmware of one Katana-like joint node.
//
// Plant: joint-side rigid body J q'' = tau_motor + tau_ext - b q' - c sign(q') (motor inertia
// reflected through the gearbox is part of J), integrated with semi-implicit Euler at
// `physics_step_us`, hard stops at the joint limits, a holding brake. Controller (own rate,
// `control_period_us`): cascaded position-P / velocity-PI loop on the quantized encoder
// (position read in counts, velocity from count differences, low-pass filtered), velocity and
// torque saturation. Firmware: SYNC -> sample + FEEDBACK, COMMAND -> setpoint (repeats
// ignored, bad checksums counted), CONTROL -> enable / disable / fault reset, watchdog (no fresh
// command within the timeout -> brake + FAULT), HEARTBEAT, a transport delay on both directions,
// scheduled external pushes. Time is injected: step(now_us) never reads a clock.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "bmds/firmware_sim/can_port.hpp"
#include "bmds/firmware_sim/protocol.hpp"

namespace bmds::fw {

struct ServoParams {
  int node = 1;                       ///< 1..6; joint index node-1 in COMMAND
  double inertia_kgm2 = 0.05;         ///< joint-side, including reflected rotor inertia
  double viscous_nm_s_per_rad = 0.4;  ///< b
  double coulomb_nm = 0.15;           ///< c
  double torque_limit_nm = 12.0;      ///< motor torque through the gearbox
  double velocity_limit_rad_s = 2.5;
  double brake_torque_nm = 20.0;
  double min_angle_rad = -3.0;  ///< hard stops
  double max_angle_rad = 3.0;
  double initial_angle_rad = 0.0;
  std::uint32_t physics_step_us = 50;
  std::uint32_t control_period_us = 200;  ///< multiple of physics_step_us
  double position_gain_per_s = 60.0;      ///< kp: velocity setpoint per position error
  double velocity_gain_nm_s_per_rad = 15.0;
  double velocity_integral_nm_per_rad = 1200.0;
  double counts_per_rad = 32594.9;  ///< 512-line encoder x4 x 100:1 gearbox / 2 pi
  double velocity_filter_tau_s = 0.001;
  std::uint32_t transport_delay_us = 60;  ///< receive and transmit latency of the node
  std::uint32_t watchdog_timeout_us = 20000;
  std::uint32_t heartbeat_period_us = 100000;
};

/// A scheduled perturbation from `at_us`: the joint is dragged by `displacement_rad` and/or an
/// external torque `torque_nm` acts, both over `duration_us`. The displacement is imposed (a
/// stiff hand moving the link; the motor cannot resist) along a half-cosine, peak speed
/// pi/2 x displacement / duration;
/// with duration 0 it is applied at once, a jump no real joint makes (the controller reports
/// such feedback as implausible).
struct ExternalPush {
  std::uint64_t at_us = 0;
  double displacement_rad = 0.0;
  double torque_nm = 0.0;
  std::uint64_t duration_us = 0;
};

/// A fault in the node's feedback path behind the checksum (encoder interface, firmware): from
/// `at_us` for `duration_us` (0: for good) the position in FEEDBACK frames is off by
/// `offset_rad`; the joint itself and the node's own loop are unaffected.
struct FeedbackGlitch {
  std::uint64_t at_us = 0;
  double offset_rad = 0.0;
  std::uint64_t duration_us = 0;
};

struct ServoStats {
  std::uint64_t commands_applied = 0;
  std::uint64_t commands_repeated = 0;
  std::uint64_t bad_frames = 0;
  std::uint64_t setpoints_clamped = 0;
  std::uint64_t feedback_sent = 0;
  std::uint64_t send_failures = 0;
  std::uint64_t rx_overflows = 0;  ///< old frames dropped because the receive queue was full
};

class ServoNode {
 public:
  /// Real-time safe: no (configure time).
  ServoNode(const ServoParams& params, CanPort& port);
  /// Real-time safe: no.
  void add_push(const ExternalPush& push);
  /// Real-time safe: yes (one glitch at a time; a later call replaces it).
  void set_feedback_glitch(const FeedbackGlitch& glitch) noexcept { glitch_ = glitch; }

  /// Advances the node to `now_us` (non-decreasing): frames in, loops, physics, frames out.
  /// Real-time safe: yes.
  void step(std::uint64_t now_us) noexcept;

  double angle_rad() const { return angle_rad_; }  ///< true joint angle (not quantized)
  double velocity_rad_s() const { return velocity_rad_s_; }
  double setpoint_rad() const { return setpoint_rad_; }
  NodeState state() const { return state_; }
  ServoFault fault() const { return fault_; }
  const ServoStats& stats() const { return stats_; }
  const ServoParams& params() const { return params_; }

 private:
  struct Timed {
    CanFrame frame;
    std::uint64_t due_us;
  };
  static constexpr int kQueue = 128;
  struct Queue {
    std::array<Timed, kQueue> items{};
    int head = 0, count = 0;
    /// Appends; when full, drops the oldest entry and returns false.
    bool push(const CanFrame& f, std::uint64_t due) noexcept;
    bool pop_due(std::uint64_t now, CanFrame& f) noexcept;
  };

  void handle(const CanFrame& frame, std::uint64_t now_us) noexcept;
  void enter_fault(ServoFault fault, std::uint64_t now_us) noexcept;
  void queue_tx(const CanFrame& frame, std::uint64_t now_us) noexcept;
  void control_tick() noexcept;
  void physics_tick(std::uint64_t t_us) noexcept;
  double measured_angle() const noexcept;

  ServoParams params_;
  CanPort& port_;
  std::vector<ExternalPush> pushes_;
  Queue rx_, tx_;
  NodeState state_ = NodeState::kPreOperational;
  ServoFault fault_ = ServoFault::kNone;
  double angle_rad_, velocity_rad_s_ = 0.0;
  double setpoint_rad_, velocity_ff_rad_s_ = 0.0;
  double torque_nm_ = 0.0, integral_nm_ = 0.0;
  double velocity_estimate_rad_s_ = 0.0, last_measured_rad_;
  std::uint64_t time_us_ = 0, next_control_us_ = 0, next_heartbeat_us_;
  std::uint64_t last_command_us_ = 0, last_bad_frame_report_us_ = 0;
  std::size_t next_push_ = 0;
  std::uint64_t push_torque_until_us_ = 0;
  double push_torque_nm_ = 0.0;
  // The displacement push in progress: where the hand took the link, how far, from when.
  double drag_origin_rad_ = 0.0, drag_total_rad_ = 0.0;
  std::uint64_t drag_start_us_ = 0, drag_duration_us_ = 0;
  FeedbackGlitch glitch_{};
  bool have_command_seq_ = false, have_control_seq_ = false, at_limit_ = false;
  bool clamped_ = false;
  std::uint8_t last_command_seq_ = 0, last_control_seq_ = 0;
  std::uint8_t feedback_seq_ = 0, heartbeat_seq_ = 0, fault_seq_ = 0;
  ServoStats stats_;
};

}  // namespace bmds::fw
