// Streaming API for a periodic controller (e.g. 1 kHz over CAN): feed the measured state and
// the current time every period, get the position setpoint for the next period.
// Header-only, C++17, no heap, no exceptions; the clock is injected (`now_us`), never read.
#pragma once

#include <cstdint>

#include "bmds/runtime/integrate.hpp"

namespace bmds {

/// What a Stepper step did. Anything but kOk holds the previous setpoint (zero velocity).
enum class StepStatus : unsigned char {
  kOk = 0,
  kNotReset = 1,           ///< step() before reset(): nothing to hold, setpoint = measured
  kNonFiniteState = 2,     ///< the measured state had a NaN/Inf: previous setpoint held
  kTimeWentBackwards = 3,  ///< now_us earlier than the previous step: previous setpoint held
  kModelError = 4,         ///< the evaluator refused the model (malformed view)
  kNonFiniteResult = 5,    ///< f or the setpoint overflowed (a state far beyond the model)
};

/// Configuration of a Stepper; set once, before the loop.
template <typename Scalar>
struct StepperConfig {
  std::int64_t period_us = 1000;  ///< control period: setpoints look this far ahead
  Scalar max_speed_per_s = 0;     ///< |xi_dot| limit in state units per second; 0 = none
};

/// One period's output.
template <typename Scalar, int Dim>
struct StepOutput {
  StateVector<Scalar, Dim> setpoint;  ///< position to reach at now_us + period_us
  StateVector<Scalar, Dim> velocity;  ///< the (limited) f(measured) that produced it
  int region = 0;                     ///< as Evaluation::region
  bool in_domain = false;             ///< as Evaluation::in_domain
  bool speed_limited = false;
  StepStatus status = StepStatus::kOk;
};

/// Holds the little state a periodic loop needs: the last setpoint (held on bad input), the
/// last time stamp, and counters of late and rejected steps. The model is referenced, not
/// copied: `model` must outlive the Stepper (a generated header's constexpr view always does).
template <typename View>
class Stepper {
 public:
  using Scalar = typename View::Scalar;
  using State = StateVector<Scalar, View::Dim>;
  using Output = StepOutput<Scalar, View::Dim>;

  /// Real-time safe: yes.
  Stepper(const View& model, const StepperConfig<Scalar>& config) noexcept
      : model_(&model), config_(config) {
    last_setpoint_.setZero(model.dim);
  }

  /// Starts (or restarts) a motion at xi0 at time now_us. Real-time safe: yes.
  void reset(const State& xi0, std::int64_t now_us) noexcept {
    last_setpoint_ = xi0;
    last_time_us_ = now_us;
    is_reset_ = true;
  }

  /// Setpoint for the next period from the measured state: measured + period * f(measured)
  /// (integrate_step, closed loop). Counts a step as late when more than 1.5 periods passed
  /// since the previous one (the setpoint is still computed: the motion field is stateless).
  /// On bad input the previous setpoint is held. Real-time safe: yes.
  Output step(std::int64_t now_us, const State& measured) noexcept {
    Output out;
    if (!is_reset_) {
      out.setpoint = measured;
      out.velocity.setZero(model_->dim);
      out.status = StepStatus::kNotReset;
      ++rejected_steps_;
      return out;
    }
    out.setpoint = last_setpoint_;
    out.velocity.setZero(model_->dim);
    if (now_us < last_time_us_) {
      out.status = StepStatus::kTimeWentBackwards;
      ++rejected_steps_;
      return out;
    }
    if (2 * (now_us - last_time_us_) > 3 * config_.period_us) ++late_steps_;
    last_time_us_ = now_us;
    const Scalar dt_s = static_cast<Scalar>(config_.period_us) * Scalar(1e-6);
    const auto step = integrate_step(*model_, measured, dt_s, config_.max_speed_per_s);
    if (step.evaluation.status != Status::kOk) {
      out.status = step.evaluation.status == Status::kNonFiniteState ? StepStatus::kNonFiniteState
                   : step.evaluation.status == Status::kNonFiniteResult
                       ? StepStatus::kNonFiniteResult
                       : StepStatus::kModelError;
      ++rejected_steps_;
      return out;
    }
    out.setpoint = step.next;
    out.velocity = step.evaluation.velocity;
    out.region = step.evaluation.region;
    out.in_domain = step.evaluation.in_domain;
    out.speed_limited = step.speed_limited;
    last_setpoint_ = step.next;
    return out;
  }

  std::uint64_t late_steps() const noexcept { return late_steps_; }
  std::uint64_t rejected_steps() const noexcept { return rejected_steps_; }
  const StepperConfig<Scalar>& config() const noexcept { return config_; }

 private:
  const View* model_;
  StepperConfig<Scalar> config_;
  State last_setpoint_;
  std::int64_t last_time_us_ = 0;
  bool is_reset_ = false;
  std::uint64_t late_steps_ = 0;
  std::uint64_t rejected_steps_ = 0;
};

}  // namespace bmds
