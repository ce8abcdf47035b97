// The rules every loaded number follows, shared by the CSV and .mat readers and the set
// checks, so that each states them once (docs/input-formats.md, "Limits").
#pragma once

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "bmds/trainer/input_limits.hpp"

namespace bmds::trainer {

inline std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

/// Why a position, velocity or time stamp is refused: NaN, Inf, or beyond kMaxAbsValue.
inline std::optional<std::string> value_problem(double x) {
  if (std::isnan(x)) return "NaN is not allowed";
  if (std::isinf(x)) return "Inf is not allowed";
  if (std::abs(x) > kMaxAbsValue) {
    return number_text(x) + " is beyond the limit |value| <= " + number_text(kMaxAbsValue);
  }
  return std::nullopt;
}

/// Why time stamp `t` may not follow `previous` in one demo: not increasing, or closer than
/// kMinTimeStep.
inline std::optional<std::string> time_step_problem(double previous, double t) {
  if (!(t > previous)) {
    return "time not strictly increasing: " + number_text(t) + " after " + number_text(previous);
  }
  if (!(t - previous >= kMinTimeStep)) {
    return "time step " + number_text(t - previous) + " s (from " + number_text(previous) +
           ") is below the minimum " + number_text(kMinTimeStep) + " s";
  }
  return std::nullopt;
}

/// The longest sample period accepted [s] (with kMaxSamplesPerDemo samples, times stay
/// below kMaxAbsValue). The message below spells out both bounds.
inline constexpr double kMaxSamplePeriod = 1e6;
static_assert(kMinTimeStep == 1e-9 && kMaxSamplePeriod == 1e6, "update dt_problem's message");

/// Why a given sample period (--dt) is refused.
inline std::optional<std::string> dt_problem(double dt) {
  if (!(dt >= kMinTimeStep && dt <= kMaxSamplePeriod)) {
    return "the given sample period must be a positive, finite number of seconds in [1e-9, "
           "1e6], found " +
           number_text(dt);
  }
  return std::nullopt;
}

}  // namespace bmds::trainer
