// Algorithm 1 of the paper: Binary Merging with restarts (docs/interpretation.md).
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bmds/model/model_file.hpp"
#include "bmds/trainer/demonstration.hpp"
#include "bmds/trainer/parameters.hpp"
#include "bmds/trainer/training_report.hpp"

namespace bmds::trainer {

/// Training could not produce a model (the initial model fails a condition, e_max is below the
/// initial error, ...). The message says why and what to change.
class TrainingError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct TrainingResult {
  model::ModelFile model;             ///< ready to write (no wall time inside: reproducible)
  TrainingReport report;              ///< what model.parameters and model.report hold
  double seconds = 0.0;               ///< wall time of training
  std::vector<std::string> warnings;  ///< preprocessing warnings, d2 leftovers, backtracking
};

/// Called with one line of progress (merges done, K, e_bar) now and then.
using ProgressFn = std::function<void(const std::string&)>;

TrainingResult train(const Demonstrations& demos, const TrainParameters& params,
                     const ProgressFn& progress = {});

}  // namespace bmds::trainer
