// What the firmware_sim programs add to CLI11 (the parser of the bmds tool): exit code 2 for
// every usage error, and a check that numbers are finite (CLI11 itself reads "nan" and "inf").
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <optional>
#include <string>

namespace bmds::fw::cli {

/// The exit code for a parse error: 0 after --help, 2 for a usage error. CLI11 prints the
/// message (or the help text).
inline int exit_code(const CLI::App& app, const CLI::ParseError& error) {
  return app.exit(error) == 0 ? 0 : 2;
}

/// Parses the command line, then runs `check` (which may refuse()); empty to go on, else the
/// code main() returns: 0 after --help, 2 for a usage error.
template <typename Check>
std::optional<int> parse(CLI::App& app, int argc, char** argv, Check&& check) {
  try {
    app.parse(argc, argv);
    check();
  } catch (const CLI::ParseError& e) {
    return exit_code(app, e);
  }
  return std::nullopt;
}

inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  return parse(app, argc, argv, [] {});
}

/// Refuses a value (or an item of a list) that is not a finite number.
inline CLI::Validator finite() {
  return CLI::Validator(
      [](std::string& text) {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value))
          return "not a finite number: '" + text + "'";
        return std::string();
      },
      "FINITE");
}

/// A usage error found after parsing (a value out of range, options that contradict).
[[noreturn]] inline void refuse(const std::string& option, const std::string& problem) {
  throw CLI::ValidationError(option, problem);
}

}  // namespace bmds::fw::cli
