// The benchmark's seam to the BM trainer (bmds::trainer::train, Algorithm 1).
#pragma once

#include "bmds/evaluation/benchmark.hpp"
#include "bmds/trainer/parameters.hpp"

namespace bmds::evaluation {

/// Trains BM with `params` and wraps the model file in a BmModel (the runtime's evaluator).
/// Throws trainer::TrainingError when training fails (the benchmark records it as a note).
BmTrainer make_bm_trainer(const trainer::TrainParameters& params);

}  // namespace bmds::evaluation
