// The firmware example's controller cycle: firmware_sim's JointController, the shipped 1 kHz
// loop, following a generated model on the target, against ideal position servos behind a
// loopback port (each FEEDBACK reports the position of the last COMMAND). Every frame the
// controller sends and its reference's bits after every cycle go into one hash, so a target
// that commanded different bits would print a different line. Real-time safe: yes (no heap, no
// exceptions, no I/O).
#pragma once

#include <cstdint>

#include "bmds/firmware_sim/joint_controller.hpp"
#include "bmds/runtime/fingerprint.hpp"

namespace bmds_firmware {

/// N ideal servos on a loopback bus: SYNC -> N FEEDBACK frames (and a HEARTBEAT every 100th),
/// CONTROL enable -> enabled, COMMAND -> the servos are at the commanded positions.
template <int N>
class LoopbackServos final : public bmds::fw::CanPort {
 public:
  LoopbackServos(const double* start_rad, bmds::Fnv1a64& hash) noexcept : hash_(hash) {
    for (int j = 0; j < N; ++j) position_urad_[j] = bmds::fw::to_position_urad(start_rad[j]);
  }

  bool send(const bmds::fw::CanFrame& frame, std::uint64_t now_us) noexcept override {
    hash_.add_byte(static_cast<std::uint8_t>(frame.id >> 8));
    hash_.add_byte(static_cast<std::uint8_t>(frame.id));
    hash_.add_byte(frame.len);
    for (int i = 0; i < frame.len; ++i) hash_.add_byte(frame.data[i]);
    ++frames_sent_;
    int node = 0;
    switch (bmds::fw::classify(frame.id, &node)) {
      case bmds::fw::MessageKind::kSync: {
        bmds::fw::SyncMsg sync;
        if (bmds::fw::decode(frame, sync) == bmds::fw::DecodeStatus::kOk) answer(sync, now_us);
        break;
      }
      case bmds::fw::MessageKind::kControl: {
        bmds::fw::ControlMsg control;
        if (bmds::fw::decode(frame, control) == bmds::fw::DecodeStatus::kOk)
          enabled_ = control.command == bmds::fw::ControlCommand::kEnable;
        break;
      }
      case bmds::fw::MessageKind::kCommand: {
        bmds::fw::CommandMsg command;
        if (bmds::fw::decode(frame, command) == bmds::fw::DecodeStatus::kOk) {
          command_seq_ = command.seq;
          for (int j = 0; j < N; ++j) position_urad_[j] = command.position_urad[j];
        }
        break;
      }
      default:
        break;
    }
    return true;
  }

  bool receive(bmds::fw::RxFrame& out) noexcept override {
    if (head_ == tail_) return false;
    out = inbox_[head_ % kInbox];
    ++head_;
    return true;
  }

  std::uint32_t frames_sent() const noexcept { return frames_sent_; }

 private:
  static constexpr unsigned kInbox = 2 * N + 4;

  void push(const bmds::fw::CanFrame& frame, std::uint64_t now_us) noexcept {
    if (tail_ - head_ >= kInbox) return;  // full: dropped (cannot happen at one SYNC a cycle)
    inbox_[tail_ % kInbox] = bmds::fw::RxFrame{frame, now_us};
    ++tail_;
  }

  void answer(const bmds::fw::SyncMsg& sync, std::uint64_t now_us) noexcept {
    for (int j = 0; j < N; ++j) {
      bmds::fw::FeedbackMsg feedback;
      feedback.node = j + 1;
      feedback.seq = ++feedback_seq_[j];
      feedback.sync_seq = sync.seq;
      feedback.command_seq = command_seq_;
      feedback.status = enabled_ ? bmds::fw::kStatusEnabled : bmds::fw::kStatusBraked;
      feedback.position_urad = position_urad_[j];
      bmds::fw::CanFrame frame;
      bmds::fw::encode(feedback, frame);
      push(frame, now_us);
    }
    if (syncs_++ % 100 == 0) {
      for (int j = 0; j < N; ++j) {
        bmds::fw::HeartbeatMsg heartbeat;
        heartbeat.node = j + 1;
        heartbeat.seq = ++heartbeat_seq_[j];
        heartbeat.state =
            enabled_ ? bmds::fw::NodeState::kOperational : bmds::fw::NodeState::kPreOperational;
        bmds::fw::CanFrame frame;
        bmds::fw::encode(heartbeat, frame);
        push(frame, now_us);
      }
    }
  }

  bmds::Fnv1a64& hash_;
  std::int32_t position_urad_[N] = {};
  std::uint8_t feedback_seq_[N] = {}, heartbeat_seq_[N] = {};
  std::uint8_t command_seq_ = 0;
  bool enabled_ = false;
  std::uint32_t syncs_ = 0, frames_sent_ = 0;
  bmds::fw::RxFrame inbox_[kInbox] = {};
  unsigned head_ = 0, tail_ = 0;
};

/// The controller configuration of the example: +-3 rad, the first two joints limited to
/// 0.25 rad/s (so that the runtime's per-joint scaling is part of the hash), 1 kHz.
template <int N>
bmds::fw::ControllerConfig<N> example_config() noexcept {
  bmds::fw::ControllerConfig<N> config;
  for (int j = 0; j < N; ++j) {
    config.min_angle_rad[j] = -3.0;
    config.max_angle_rad[j] = 3.0;
    config.velocity_limit_rad_s[j] = j < 2 ? 0.25 : 1.0;
    config.stop_deceleration_rad_s2[j] = 5.0;
  }
  return config;
}

template <typename Scalar, int Dim>
struct ControllerRunResult {
  std::uint64_t hash = 0;
  std::uint64_t cycles = 0, commands = 0;
  std::uint32_t frames = 0;
  bool faulted = false;
  bmds::StateVector<Scalar, Dim> final_reference;
};

/// Runs the controller on `model` for `duration_us` of virtual time from `start_rad`, polled
/// every 50 us. The controller is large (its SYNC bookkeeping): the caller passes it in, so
/// that it need not live on a small target's stack.
template <typename View>
ControllerRunResult<typename View::Scalar, View::Dim> run_controller(
    const View& model, const double* start_rad, std::uint64_t duration_us,
    bmds::fw::JointController<View::Dim, View>& controller) noexcept {
  constexpr int n = View::Dim;
  ControllerRunResult<typename View::Scalar, View::Dim> result;
  bmds::Fnv1a64 hash;
  LoopbackServos<n> servos(start_rad, hash);
  controller.configure(example_config<n>(), model, servos, 0);
  std::uint64_t cycles = 0;
  for (std::uint64_t now_us = 0; now_us <= duration_us; now_us += 50) {
    controller.poll(now_us);
    if (controller.stats().cycles == cycles) continue;
    cycles = controller.stats().cycles;
    for (int j = 0; j < n; ++j) hash.add_bits(controller.reference()[j]);
  }
  result.hash = hash.value();
  result.cycles = controller.stats().cycles;
  result.commands = controller.stats().commands_sent;
  result.frames = servos.frames_sent();
  result.faulted = controller.fault().reason != bmds::fw::ControllerFault::kNone;
  result.final_reference = controller.reference();
  return result;
}

}  // namespace bmds_firmware
