// The joint-space controller: each cycle it paces the bus with SYNC, reads FEEDBACK, steps the
// model's dynamical system xi_dot = f(xi) into the next setpoint through the runtime's
// integrate_step (Eq. 10, explicit Euler xi_{k+1} = xi_k + dt f(xi_k), f scaled as a whole into
// the joints' velocity limits), in the model's scalar type, and sends one COMMAND for all joints.
// The reference is kept in that type too, so a float model commands exactly the bits that the
// cross-target tests compare (toolchains/firmware_example). configure() is the only place that
// may allocate; poll() never does (tests/firmware_sim/test_can_no_alloc.cpp counts).
//
// Following the DS: the reference xi is integrated from its own previous value, so the
// setpoint is smooth; when the measured joints are further than `resync_threshold_rad` from it
// (a push), xi restarts from the measured state and the DS adapts from where the arm really is
// (the real-time adaptation to perturbations the paper demonstrates).
//
// Safety (docs/firmware-sim.md): stale or missing feedback beyond a timeout, a silent node, a
// checksum error, a bus error, NaN anywhere, a setpoint beyond a joint limit, a servo fault ->
// the DS is no longer followed, the setpoint decelerates to rest within the limits (controlled
// stop), is held for `hold_us`, then the servos are disabled (brakes). The first fault is the
// reported reason. Every COMMAND is clamped into [min + margin, max - margin].
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>

#include "bmds/firmware_sim/can_port.hpp"
#include "bmds/firmware_sim/protocol.hpp"
#include "bmds/runtime/integrate.hpp"

namespace bmds::fw {

enum class ControllerState : std::uint8_t {
  kWaitingForNodes,  ///< SYNC running, waiting for feedback and heartbeat of every node
  kEnabling,         ///< CONTROL enable sent, holding the measured pose
  kRunning,          ///< following the DS
  kStopping,         ///< fault: decelerating the setpoint to rest
  kHolding,          ///< fault: holding the stopped setpoint
  kStopped,          ///< fault: servos disabled (braked)
};

enum class ControllerFault : std::uint8_t {
  kNone = 0,
  kStartupTimeout,
  kStaleFeedback,
  kSilentNode,
  kChecksumError,
  kBusError,
  kNonFinite,
  kSetpointBeyondLimit,
  kServoFault,
  kImplausibleFeedback,
  kModelError,
};

inline const char* to_string(ControllerFault fault) noexcept {
  switch (fault) {
    case ControllerFault::kNone:
      return "none";
    case ControllerFault::kStartupTimeout:
      return "startup timeout (a node never answered)";
    case ControllerFault::kStaleFeedback:
      return "stale or missing feedback beyond the timeout";
    case ControllerFault::kSilentNode:
      return "silent node (no heartbeat within the timeout)";
    case ControllerFault::kChecksumError:
      return "payload checksum error";
    case ControllerFault::kBusError:
      return "CAN bus error";
    case ControllerFault::kNonFinite:
      return "NaN or infinity in the dynamical system";
    case ControllerFault::kSetpointBeyondLimit:
      return "setpoint beyond a joint limit";
    case ControllerFault::kServoFault:
      return "servo reported a fault";
    case ControllerFault::kImplausibleFeedback:
      return "implausible feedback";
    case ControllerFault::kModelError:
      return "the evaluator refused the model (malformed view)";
  }
  return "?";
}

inline const char* to_string(ControllerState state) noexcept {
  switch (state) {
    case ControllerState::kWaitingForNodes:
      return "waiting-for-nodes";
    case ControllerState::kEnabling:
      return "enabling";
    case ControllerState::kRunning:
      return "running";
    case ControllerState::kStopping:
      return "stopping";
    case ControllerState::kHolding:
      return "holding";
    case ControllerState::kStopped:
      return "stopped";
  }
  return "?";
}

template <int N>
struct ControllerConfig {
  static_assert(N >= 1 && N <= kMaxJoints, "one COMMAND frame carries up to 6 joints");
  std::uint32_t period_us = 1000;
  std::uint32_t compute_offset_us = 750;  ///< after SYNC: FEEDBACK is in, COMMAND goes out
  std::uint32_t feedback_timeout_us = 3000;
  std::uint32_t heartbeat_timeout_us = 350000;
  std::uint32_t startup_timeout_us = 500000;
  std::uint32_t hold_us = 200000;
  std::uint32_t max_checksum_errors = 0;  ///< tolerated before the fault reaction
  std::uint32_t max_bus_errors = 0;       ///< tolerated error frames (bus-off never is)
  double resync_threshold_rad = 0.02;
  double limit_margin_rad = 0.02;  ///< commands stay this far inside the limits
  double min_angle_rad[N] = {};
  double max_angle_rad[N] = {};
  double velocity_limit_rad_s[N] = {};
  double stop_deceleration_rad_s2[N] = {};
  /// Fastest a joint can really move, pushed included [rad/s]; feedback that changes by more
  /// than this allows between two samples (plus the feedback timeout: the sample times are
  /// uncertain by that much) is implausible. 0: no check.
  double max_plausible_speed_rad_s[N] = {};
};

/// FaultReport::detail of kImplausibleFeedback.
inline constexpr std::uint8_t kImplausibleOutOfRange = 1;  ///< > 0.1 rad outside the range
inline constexpr std::uint8_t kImplausibleJump = 2;        ///< moved faster than possible

struct FaultReport {
  ControllerFault reason = ControllerFault::kNone;
  int node = 0;  ///< 0: not node-specific
  std::uint64_t at_us = 0;
  std::uint8_t detail = 0;
};

struct ControllerStats {
  std::uint64_t cycles = 0;
  std::uint64_t commands_sent = 0;
  std::uint64_t late_feedback = 0;  ///< joint-cycles without fresh feedback at compute time
  std::uint64_t repeated_frames = 0;
  std::uint64_t checksum_errors = 0;
  std::uint64_t bus_errors = 0;
  std::uint64_t resyncs = 0;
  std::uint64_t faults_after_first = 0;
  std::uint64_t send_failures = 0;
  std::uint64_t missed_cycles = 0;  ///< wall clock: cycles skipped because poll() came too late
};

/// `View` is a BM model view in joint space (a generated header's, the trainer's with a fixed
/// dimension, or LinearAttractorModel), held by value: the arrays it points to must outlive
/// the controller (a generated header's always do).
template <int N, typename View>
class JointController {
 public:
  using Scalar = typename View::Scalar;
  using State = StateVector<Scalar, View::Dim>;
  static_assert(View::Dim == N || View::Dim == Eigen::Dynamic,
                "the model's dimension is the number of joints");

  /// Sets everything up. Real-time safe: no (the only allocating step, although nothing here
  /// needs the heap today).
  void configure(const ControllerConfig<N>& config, const View& model, CanPort& port,
                 std::uint64_t now_us) {
    config_ = config;
    model_ = model;
    port_ = &port;
    xi_.setZero(N);
    for (int j = 0; j < N; ++j)
      limits_.max_rate_per_s[j] = static_cast<Scalar>(config.velocity_limit_rad_s[j]);
    state_ = ControllerState::kWaitingForNodes;
    fault_ = FaultReport{};
    stats_ = ControllerStats{};
    start_us_ = now_us;
    next_sync_us_ = now_us;
    compute_pending_ = false;
    previous_cycle_sync_us_ = 0;
    for (int i = 0; i < 256; ++i) sync_sent_[i] = false;
    for (int j = 0; j < N; ++j) {
      node_[j] = NodeView{};
      stop_velocity_[j] = 0.0;
    }
  }

  /// Runs everything due at `now_us` (call at least every ~50 us in virtual time, or right
  /// after each deadline in wall-clock mode). Real-time safe: yes.
  void poll(std::uint64_t now_us) noexcept {
    RxFrame rx;
    while (port_->receive(rx)) handle(rx, now_us);
    // The pending cycle first: with coarse polling it may only run when the next SYNC is due.
    if (compute_pending_ && now_us >= sync_us_ + config_.compute_offset_us) {
      compute_pending_ = false;
      cycle(now_us);
    }
    if (now_us >= next_sync_us_) {
      if (now_us >= next_sync_us_ + config_.period_us) {
        // Woken a whole period late (wall clock): skip the missed cycles rather than sending a
        // burst of SYNCs whose times lag behind the clock.
        const std::uint64_t missed = (now_us - next_sync_us_) / config_.period_us;
        stats_.missed_cycles += missed;
        next_sync_us_ += missed * config_.period_us;
      }
      SyncMsg sync;
      sync.seq = ++sync_seq_;
      CanFrame frame;
      encode(sync, frame);
      send(frame, now_us);
      sync_us_ = next_sync_us_;
      sync_time_us_[sync.seq] = sync_us_;
      sync_sent_[sync.seq] = true;
      next_sync_us_ += config_.period_us;
      compute_pending_ = true;
      if (control_repeats_ > 0) {  // CONTROL is repeated in the next cycles against loss
        send(control_frame_, now_us);
        --control_repeats_;
      }
    }
  }

  ControllerState state() const { return state_; }
  const FaultReport& fault() const { return fault_; }
  const ControllerStats& stats() const { return stats_; }
  /// The current reference (setpoint) of joint j [rad].
  double reference_rad(int j) const { return static_cast<double>(xi_[j]); }
  /// The reference in the model's scalar type: the state the runtime stepped.
  const State& reference() const { return xi_; }
  /// The velocity of joint j in the last COMMAND sent [rad/s] (after the velocity limit).
  double commanded_velocity_rad_s(int j) const { return commanded_velocity_[j]; }
  /// The last measured position of joint j [rad].
  double measured_rad(int j) const { return node_[j].position_rad; }
  std::uint64_t next_sync_us() const { return next_sync_us_; }

  /// One-line description of the fault for reports. Real-time safe: no.
  int describe_fault(char* out, int capacity) const {
    if (fault_.reason == ControllerFault::kNone)
      return std::snprintf(out, static_cast<std::size_t>(capacity), "no fault");
    const char* why = "";
    if (fault_.reason == ControllerFault::kImplausibleFeedback)
      why = fault_.detail == kImplausibleOutOfRange
                ? ": position outside the joint range"
                : ": position jumped farther than the joint can move in the time";
    return std::snprintf(out, static_cast<std::size_t>(capacity),
                         "fault at t=%.6f s: %s%s (node %d, detail %u); state %s",
                         static_cast<double>(fault_.at_us - start_us_) * 1e-6,
                         to_string(fault_.reason), why, fault_.node, fault_.detail,
                         to_string(state_));
  }

 private:
  struct NodeView {
    bool have_feedback = false, have_heartbeat = false;
    std::uint8_t last_seq = 0;
    std::uint8_t status = 0;
    double position_rad = 0.0;
    std::uint64_t fresh_us = 0;  ///< SYNC time of the newest sample answering our SYNC
    std::uint64_t heartbeat_us = 0;
    bool have_heartbeat_seq = false;
    std::uint8_t heartbeat_seq = 0;
    bool have_sample = false;  ///< the previous sample, for the plausibility check
    double sample_rad = 0.0;
    std::uint64_t sample_us = 0;
  };
  /// Encoder quantization and the protocol's 1 urad unit, with room to spare.
  static constexpr double kPlausibilitySlackRad = 1e-4;

  void send(const CanFrame& frame, std::uint64_t now_us) noexcept {
    if (!port_->send(frame, now_us)) ++stats_.send_failures;
  }

  void raise(ControllerFault reason, int node, std::uint64_t now_us,
             std::uint8_t detail = 0) noexcept {
    if (fault_.reason != ControllerFault::kNone) {
      ++stats_.faults_after_first;
      return;
    }
    fault_ = FaultReport{reason, node, now_us, detail};
    if (state_ == ControllerState::kWaitingForNodes) {
      state_ = ControllerState::kStopped;  // nothing enabled yet: nothing to stop
      return;
    }
    // Controlled stop from the reference's current velocity.
    for (int j = 0; j < N; ++j) stop_velocity_[j] = last_velocity_[j];
    state_ = ControllerState::kStopping;
  }

  void handle(const RxFrame& rx, std::uint64_t now_us) noexcept {
    const CanFrame& frame = rx.frame;
    if (frame.error) {
      ++stats_.bus_errors;
      if (frame.id == static_cast<std::uint32_t>(BusErrorClass::kBusOff) ||
          stats_.bus_errors > config_.max_bus_errors)
        raise(ControllerFault::kBusError, 0, now_us, static_cast<std::uint8_t>(frame.id));
      return;
    }
    int node = 0;
    const MessageKind kind = classify(frame.id, &node);
    if (node > N) return;  // a node we do not drive
    if (kind == MessageKind::kFeedback) {
      FeedbackMsg fb;
      const DecodeStatus status = decode(frame, fb);
      if (status != DecodeStatus::kOk) {
        checksum_or_format_error(node, now_us);
        return;
      }
      NodeView& n = node_[node - 1];
      if (n.have_feedback && fb.seq == n.last_seq) {
        ++stats_.repeated_frames;  // stale copy: never use it twice
        return;
      }
      n.have_feedback = true;
      n.last_seq = fb.seq;
      n.status = fb.status;
      n.position_rad = fb.position_urad * kPositionUnitRad;
      // The sample is as old as the SYNC it answers (a late answer still counts, with its age).
      const std::uint8_t age_cycles = static_cast<std::uint8_t>(sync_seq_ - fb.sync_seq);
      if (age_cycles < 128 && sync_sent_[fb.sync_seq] && sync_time_us_[fb.sync_seq] > n.fresh_us)
        n.fresh_us = sync_time_us_[fb.sync_seq];
      const int j = node - 1;
      // Plausibility: the encoder cannot report far outside the hard stops, and the joint
      // cannot move faster than physics allows (a glitch behind the checksum; the sample's
      // time is that of its SYNC, or now when that SYNC is unknown).
      const std::uint64_t sample_us =
          age_cycles < 128 && sync_sent_[fb.sync_seq] ? sync_time_us_[fb.sync_seq] : now_us;
      if (!(n.position_rad >= config_.min_angle_rad[j] - 0.1 &&
            n.position_rad <= config_.max_angle_rad[j] + 0.1)) {
        raise(ControllerFault::kImplausibleFeedback, node, now_us, kImplausibleOutOfRange);
      } else if (n.have_sample && config_.max_plausible_speed_rad_s[j] > 0.0) {
        const std::uint64_t gap_us = sample_us > n.sample_us ? sample_us - n.sample_us : 0;
        const double allowed_rad = config_.max_plausible_speed_rad_s[j] *
                                       static_cast<double>(gap_us + config_.feedback_timeout_us) *
                                       1e-6 +
                                   kPlausibilitySlackRad;
        if (!(std::fabs(n.position_rad - n.sample_rad) <= allowed_rad))
          raise(ControllerFault::kImplausibleFeedback, node, now_us, kImplausibleJump);
      }
      n.have_sample = true;
      n.sample_rad = n.position_rad;
      n.sample_us = sample_us;
      if ((fb.status & kStatusFault) != 0) raise(ControllerFault::kServoFault, node, now_us);
    } else if (kind == MessageKind::kHeartbeat && node >= 1) {
      HeartbeatMsg hb;
      if (decode(frame, hb) != DecodeStatus::kOk) {
        checksum_or_format_error(node, now_us);
        return;
      }
      NodeView& n = node_[node - 1];
      if (n.have_heartbeat_seq && hb.seq == n.heartbeat_seq) {
        ++stats_.repeated_frames;
        return;
      }
      n.have_heartbeat_seq = true;
      n.heartbeat_seq = hb.seq;
      n.have_heartbeat = true;
      n.heartbeat_us = now_us;
      if (hb.state == NodeState::kFault)
        raise(ControllerFault::kServoFault, node, now_us, static_cast<std::uint8_t>(hb.fault));
    } else if (kind == MessageKind::kFault) {
      FaultMsg fm;
      if (decode(frame, fm) != DecodeStatus::kOk) {
        checksum_or_format_error(node, now_us);
        return;
      }
      if (fm.code == ServoFault::kBadFrame) {
        // The servo saw a corrupted COMMAND: a checksum error on the path to it.
        checksum_or_format_error(node, now_us);
      } else {
        raise(ControllerFault::kServoFault, node, now_us, static_cast<std::uint8_t>(fm.code));
      }
    }
  }

  void checksum_or_format_error(int node, std::uint64_t now_us) noexcept {
    ++stats_.checksum_errors;
    if (stats_.checksum_errors > config_.max_checksum_errors)
      raise(ControllerFault::kChecksumError, node, now_us);
  }

  void send_control(ControlCommand command, std::uint64_t now_us) noexcept {
    ControlMsg msg;
    msg.seq = ++control_seq_;
    msg.command = command;
    msg.node_mask = static_cast<std::uint8_t>((1u << N) - 1u);
    encode(msg, control_frame_);
    send(control_frame_, now_us);
    control_repeats_ = 2;
  }

  double lower(int j) const noexcept { return config_.min_angle_rad[j] + config_.limit_margin_rad; }
  double upper(int j) const noexcept { return config_.max_angle_rad[j] - config_.limit_margin_rad; }

  void send_command(const double* velocity, std::uint64_t now_us) noexcept {
    CommandMsg cmd;
    cmd.seq = ++command_seq_;
    for (int j = 0; j < N; ++j) {
      double p = static_cast<double>(xi_[j]);
      // Last line of defence: whatever happened above, nothing outside the limits leaves here.
      if (!(p >= lower(j))) p = lower(j);
      if (!(p <= upper(j))) p = upper(j);
      double v = velocity[j] == velocity[j] ? velocity[j] : 0.0;
      const double vmax = config_.velocity_limit_rad_s[j];
      v = v > vmax ? vmax : (v < -vmax ? -vmax : v);
      cmd.position_urad[j] = to_position_urad(p);
      cmd.velocity_mrad_s[j] = to_velocity_mrad_s(v);
      commanded_velocity_[j] = v;
    }
    CanFrame frame;
    encode(cmd, frame);
    send(frame, now_us);
    ++stats_.commands_sent;
  }

  void cycle(std::uint64_t now_us) noexcept {
    ++stats_.cycles;
    // The integration step is the time since the previous cycle: one period in virtual time;
    // in wall-clock mode missed cycles make it longer (bounded, so a stall cannot jump far).
    std::uint64_t step_us = previous_cycle_sync_us_ == 0 || sync_us_ <= previous_cycle_sync_us_
                                ? config_.period_us
                                : sync_us_ - previous_cycle_sync_us_;
    if (step_us > 4u * config_.period_us) step_us = 4u * config_.period_us;
    previous_cycle_sync_us_ = sync_us_;
    const double dt_s = static_cast<double>(step_us) * 1e-6;
    // Freshness and liveness of every node.
    bool all_recent = true, all_alive = true, all_enabled = true;
    for (int j = 0; j < N; ++j) {
      const NodeView& n = node_[j];
      // This cycle's sample missing: counted; a fault only once older than the timeout.
      if (!(n.have_feedback && n.fresh_us == sync_us_) &&
          state_ != ControllerState::kWaitingForNodes)
        ++stats_.late_feedback;
      if (!n.have_feedback || now_us > n.fresh_us + config_.feedback_timeout_us) all_recent = false;
      if (!n.have_heartbeat) all_alive = false;
      if ((n.status & kStatusEnabled) == 0) all_enabled = false;
      if (state_ == ControllerState::kWaitingForNodes || state_ == ControllerState::kStopped)
        continue;
      const std::uint64_t last = n.fresh_us > enabled_us_ ? n.fresh_us : enabled_us_;
      if (now_us > last + config_.feedback_timeout_us)
        raise(ControllerFault::kStaleFeedback, j + 1, now_us);
      const std::uint64_t hb = n.heartbeat_us > enabled_us_ ? n.heartbeat_us : enabled_us_;
      if (now_us > hb + config_.heartbeat_timeout_us)
        raise(ControllerFault::kSilentNode, j + 1, now_us);
    }

    double velocity[N];
    switch (state_) {
      case ControllerState::kWaitingForNodes:
        if (all_recent && all_alive) {
          for (int j = 0; j < N; ++j) {
            xi_[j] = static_cast<Scalar>(node_[j].position_rad);
            last_velocity_[j] = 0.0;
          }
          enabled_us_ = now_us;
          send_control(ControlCommand::kEnable, now_us);
          state_ = ControllerState::kEnabling;
        } else if (now_us > start_us_ + config_.startup_timeout_us) {
          int missing = 0;
          for (int j = 0; j < N && missing == 0; ++j)
            if (!node_[j].have_feedback || !node_[j].have_heartbeat) missing = j + 1;
          raise(ControllerFault::kStartupTimeout, missing, now_us);
        }
        return;
      case ControllerState::kEnabling:
        for (int j = 0; j < N; ++j) velocity[j] = 0.0;
        send_command(velocity, now_us);
        if (all_enabled && all_recent) state_ = ControllerState::kRunning;
        return;
      case ControllerState::kRunning:
        if (!follow(step_us, now_us)) break;
        return;
      case ControllerState::kStopping:
      case ControllerState::kHolding:
      case ControllerState::kStopped:
        break;
    }
    fault_cycle(dt_s, now_us);
  }

  /// One cycle of following the model: resync to the measured joints after a push, the
  /// runtime's step (in Scalar), the limit checks, the COMMAND. False after a fault (the caller
  /// starts the controlled stop).
  bool follow(std::uint64_t step_us, std::uint64_t now_us) noexcept {
    bool resync = false;
    for (int j = 0; j < N; ++j)
      if (std::fabs(node_[j].position_rad - static_cast<double>(xi_[j])) >
          config_.resync_threshold_rad)
        resync = true;
    if (resync) {
      ++stats_.resyncs;
      for (int j = 0; j < N; ++j) xi_[j] = static_cast<Scalar>(node_[j].position_rad);
    }
    // The same period as Stepper: integer microseconds, then seconds in Scalar.
    const Scalar dt_s = static_cast<Scalar>(step_us) * Scalar(1e-6);
    const IntegrationStep<Scalar, View::Dim> step = integrate_step(model_, xi_, dt_s, limits_);
    if (step.evaluation.status != Status::kOk) {
      // kOk guarantees a finite velocity and next state; anything else stops the motion.
      raise(step.evaluation.status == Status::kTooManyGaussians ? ControllerFault::kModelError
                                                                : ControllerFault::kNonFinite,
            0, now_us);
      return false;
    }
    double velocity[N];
    for (int j = 0; j < N; ++j) velocity[j] = static_cast<double>(step.evaluation.velocity[j]);
    int beyond_joint = 0;
    State next = step.next;
    for (int j = 0; j < N; ++j) {
      const double p = static_cast<double>(next[j]);
      if (p < lower(j) || p > upper(j)) {
        if (beyond_joint == 0) beyond_joint = j + 1;
        next[j] = static_cast<Scalar>(p < lower(j) ? lower(j) : upper(j));
        velocity[j] = 0.0;
      }
    }
    xi_ = next;
    for (int j = 0; j < N; ++j) last_velocity_[j] = velocity[j];
    if (beyond_joint != 0) {
      // The clamped setpoint becomes the start of the controlled stop.
      raise(ControllerFault::kSetpointBeyondLimit, beyond_joint, now_us);
      return false;
    }
    send_command(velocity, now_us);
    return true;
  }

  /// Controlled stop: each joint's reference velocity falls to zero at its stop deceleration,
  /// the reference staying inside the limits; then hold; then disable the servos.
  void fault_cycle(double dt_s, std::uint64_t now_us) noexcept {
    double velocity[N];
    if (state_ == ControllerState::kStopping) {
      bool at_rest = true;
      for (int j = 0; j < N; ++j) {
        double v = stop_velocity_[j] == stop_velocity_[j] ? stop_velocity_[j] : 0.0;
        const double dv = config_.stop_deceleration_rad_s2[j] * dt_s;
        v = v > dv ? v - dv : (v < -dv ? v + dv : 0.0);
        double p = static_cast<double>(xi_[j]) + v * dt_s;
        if (!(p == p)) p = node_[j].position_rad;
        if (p < lower(j) || p > upper(j)) {
          p = p < lower(j) ? lower(j) : upper(j);
          v = 0.0;
        }
        xi_[j] = static_cast<Scalar>(p);
        stop_velocity_[j] = v;
        velocity[j] = v;
        if (v != 0.0) at_rest = false;
      }
      send_command(velocity, now_us);
      if (at_rest) {
        state_ = ControllerState::kHolding;
        hold_until_us_ = now_us + config_.hold_us;
      }
    } else if (state_ == ControllerState::kHolding) {
      for (int j = 0; j < N; ++j) velocity[j] = 0.0;
      send_command(velocity, now_us);
      if (now_us >= hold_until_us_) {
        send_control(ControlCommand::kDisable, now_us);
        state_ = ControllerState::kStopped;
      }
    }
  }

  ControllerConfig<N> config_{};
  View model_{};
  AxisRateLimits<Scalar, View::Dim> limits_{};
  CanPort* port_ = nullptr;
  ControllerState state_ = ControllerState::kWaitingForNodes;
  FaultReport fault_{};
  ControllerStats stats_{};
  NodeView node_[N] = {};
  State xi_ = State::Zero(N);  ///< the reference, in the model's scalar type
  double last_velocity_[N] = {};
  double stop_velocity_[N] = {};
  double commanded_velocity_[N] = {};
  CanFrame control_frame_{};
  int control_repeats_ = 0;
  std::uint64_t start_us_ = 0, next_sync_us_ = 0, sync_us_ = 0, enabled_us_ = 0;
  std::uint64_t hold_until_us_ = 0, previous_cycle_sync_us_ = 0;
  bool compute_pending_ = false;
  std::uint8_t sync_seq_ = 0, command_seq_ = 0, control_seq_ = 0;
  std::uint64_t sync_time_us_[256] = {};  ///< when each SYNC sequence number was last sent
  bool sync_sent_[256] = {};
};

}  // namespace bmds::fw
