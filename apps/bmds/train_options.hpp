// The options of `bmds train` besides its inputs and output: Algorithm 1's parameters, the
// loader's, the demo selection. One table for the command line and the Python module
// (bmds.train(demos, **options)), so both take the same names, defaults, ranges and messages.
#pragma once

#include <CLI/CLI.hpp>
#include <vector>

#include "bmds/trainer/demonstration.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "bmds/trainer/parameters.hpp"

namespace bmds::app {

struct TrainOptions {
  trainer::TrainParameters params;
  trainer::LoadOptions load;
  double dt = 0.0;
  double e_max = 0.0;
  double b_core = 0.0;
  const CLI::Option* dt_given = nullptr;  ///< options without a default: set only when given
  const CLI::Option* e_max_given = nullptr;
  const CLI::Option* b_core_given = nullptr;
  bool retry_changed = false;
  bool never_retry = false;
  bool no_repair = false;
  bool paper_field = false;
  bool lyapunov = false;
  bool no_lyapunov = false;
  double band_width = 0.0;
  const CLI::Option* band_width_given = nullptr;
  std::vector<int> demos;  ///< 1-based selection over all loaded demos; empty = all
  bool quiet = false;
};

/// Registers the options on `cmd` (the `train` subcommand, or the Python module's parser).
void add_train_options(CLI::App& cmd, TrainOptions& options);

/// After parsing: the options given explicitly applied to params and load, which are then
/// checked (trainer::check_parameters, check_load_options: InputError naming the option).
void resolve_train_options(TrainOptions& options);

/// Keeps the demos listed (1-based, in the order of the inputs); empty keeps all. InputError
/// for a pick that does not exist.
trainer::Demonstrations select_demos(trainer::Demonstrations all, const std::vector<int>& picks);

}  // namespace bmds::app
