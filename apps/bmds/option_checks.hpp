// Range checks for numeric command-line options: a bad value is a usage error (exit 2) that
// names the option and the value, never a NaN or an allocation that runs away later.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <string>

namespace bmds::app {

/// A finite number in [lo, hi] ((lo, hi] when lo_open).
inline CLI::Validator finite_in(double lo, double hi, bool lo_open = false) {
  const auto text = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return std::string(buf);
  };
  const std::string range = (lo_open ? "(" : "[") + text(lo) + ", " + text(hi) + "]";
  return CLI::Validator(
      [=](std::string& input) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(input, value)) return "not a number: " + input;
        const bool above = lo_open ? value > lo : value >= lo;
        if (std::isfinite(value) && above && value <= hi) return {};
        return "must be a finite number in " + range + ", found " + input;
      },
      "in " + range);
}

}  // namespace bmds::app
