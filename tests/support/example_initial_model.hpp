// The bundled example (seed 1) as the trainer's steps see it at the d <= 2 defaults that
// train() resolves: preprocessed, aligned, and its initial model.
#pragma once

#include "bmds/trainer/example_demonstrations.hpp"
#include "bmds/trainer/initial_model.hpp"
#include "bmds/trainer/train.hpp"

namespace bmds::test {

struct ExampleInitialModel {
  explicit ExampleInitialModel(const trainer::TrainParameters& given = {})
      : params(planar(given)),
        pre(trainer::preprocess(trainer::make_example_demonstrations(1), params)),
        aligned(trainer::align(pre, params.num_samples)),
        builder(pre, aligned, params),
        initial(trainer::build_initial_model(builder, params, {})) {}
  ExampleInitialModel(const ExampleInitialModel&) = delete;
  ExampleInitialModel& operator=(const ExampleInitialModel&) = delete;

  static trainer::TrainParameters planar(trainer::TrainParameters p) {
    p.b_core = 1.0;
    return p;
  }

  trainer::TrainParameters params;
  trainer::PreprocessedDemos pre;
  trainer::AlignedDemos aligned;
  trainer::MixtureBuilder builder;  ///< refers to the members above
  trainer::InitialModel initial;
};

}  // namespace bmds::test
