// A whole simulated cell on virtual time: the in-process bus, one servo node per joint, the
// controller and a command monitor, stepped in fixed ticks. Deterministic: the same inputs and
// seed give byte-identical candump traces.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "bmds/firmware_sim/command_monitor.hpp"
#include "bmds/firmware_sim/joint_controller.hpp"
#include "bmds/firmware_sim/servo_node.hpp"
#include "bmds/firmware_sim/virtual_bus.hpp"

namespace bmds::fw {

struct RigOptions {
  std::uint64_t seed = 1;
  std::uint32_t tick_us = 10;
  Bitrates rates;
  std::size_t trace_capacity = 0;  ///< frames to keep; 0: no trace
};

/// `View`: the model the controller follows (see JointController).
template <int N, typename View>
class VirtualRig {
 public:
  /// Builds the cell (allocates). `servos` holds N parameter sets. Real-time safe: no.
  VirtualRig(const RigOptions& options, const ServoParams* servos,
             const ControllerConfig<N>& config, const View& model)
      : options_(options),
        bus_(VirtualBus::Config{options.rates, 512, 256, options.seed}),
        controller_port_(bus_.add_port()),
        monitor_port_(bus_.add_port()),
        monitor_(monitor_port_, N, config.min_angle_rad, config.max_angle_rad,
                 config.velocity_limit_rad_s) {
    if (options.trace_capacity > 0) {
      trace_ = std::make_unique<TraceRecorder>(options.trace_capacity);
      bus_.set_trace(trace_.get());
    }
    for (int j = 0; j < N; ++j)
      servos_.push_back(std::make_unique<ServoNode>(servos[j], bus_.add_port()));
    controller_.configure(config, model, controller_port_, 0);
  }

  void add_fault(const FaultRule& rule) { bus_.add_fault(rule); }
  void add_push(int joint, const ExternalPush& push) { servos_[joint]->add_push(push); }
  void set_feedback_glitch(int joint, const FeedbackGlitch& glitch) {
    servos_[joint]->set_feedback_glitch(glitch);
  }

  /// Advances everything to `end_us`. Real-time safe: yes.
  void run_until(std::uint64_t end_us) noexcept {
    while (now_us_ < end_us) {
      now_us_ += options_.tick_us;
      step(now_us_);
    }
  }

  /// Advances to `end_us`, calling `observe(now_us)` after every tick. Real-time safe: as
  /// `observe`.
  template <typename Observer>
  void run_until(std::uint64_t end_us, Observer&& observe) {
    while (now_us_ < end_us) {
      now_us_ += options_.tick_us;
      step(now_us_);
      observe(now_us_);
    }
  }

  std::uint64_t now_us() const { return now_us_; }
  JointController<N, View>& controller() { return controller_; }
  const ServoNode& servo(int joint) const { return *servos_[joint]; }
  const VirtualBus& bus() const { return bus_; }
  const CommandMonitor& monitor() const { return monitor_; }
  const TraceRecorder* trace() const { return trace_.get(); }
  /// True joint angles of all servos.
  void angles(double* q) const {
    for (int j = 0; j < N; ++j) q[j] = servos_[j]->angle_rad();
  }

 private:
  void step(std::uint64_t t) noexcept {
    bus_.advance(t);
    for (auto& servo : servos_) servo->step(t);
    controller_.poll(t);
    monitor_.poll();
  }

  RigOptions options_;
  VirtualBus bus_;
  VirtualPort& controller_port_;
  VirtualPort& monitor_port_;
  CommandMonitor monitor_;
  std::unique_ptr<TraceRecorder> trace_;
  std::vector<std::unique_ptr<ServoNode>> servos_;
  JointController<N, View> controller_;
  std::uint64_t now_us_ = 0;
};

}  // namespace bmds::fw
