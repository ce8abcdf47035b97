// Subcommand registration for the `bmds` tool. Exit codes: 0 success, 1 a check failed
// (e.g. a model did not converge), 2 bad input or usage.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace bmds::app {

struct Commands {
  std::function<int()> run;  ///< set by the subcommand that was selected
};

void register_commands(CLI::App& app, Commands& commands);

}  // namespace bmds::app
