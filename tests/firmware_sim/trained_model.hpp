// Trains a BM model on generated demonstrations exactly as `bmds train FILE.csv` does (the CSV
// is written to a file and loaded by the trainer's loader), and offers it to
// the controller as a fixed-dimension view (the vectors a generated header has) with room for
// 64 Gaussians (the evaluator's per-call scratch; the trainer's own view has room for 2,048).
#pragma once

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "bmds/model/atomic_write.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "bmds/trainer/train.hpp"

namespace bmds::fw::test {

template <int N>
struct TrainedModel {
  static constexpr int kMaxK = 64;
  using View = bmds::ModelView<double, N, kMaxK>;
  bmds::trainer::TrainingResult result;
  bmds::model::PackedModel packed;
  View view{};
};

/// Writes `csv` to `file_name` (in the test's working directory), trains with `params`.
/// Throws what the trainer throws.
template <int N>
std::unique_ptr<TrainedModel<N>> train_on_csv(
    const std::string& csv, const std::string& file_name,
    const bmds::trainer::TrainParameters& params = bmds::trainer::TrainParameters{}) {
  bmds::model::write_file_atomically(file_name, csv);
  const bmds::trainer::Demonstrations demos =
      bmds::trainer::load_demonstrations({file_name}, bmds::trainer::LoadOptions{});
  std::remove(file_name.c_str());
  auto m = std::make_unique<TrainedModel<N>>();
  m->result = bmds::trainer::train(demos, params);
  const bmds::model::ModelFile& model = m->result.model;
  m->packed = bmds::model::pack_model(model);
  if (m->packed.num_gaussians > TrainedModel<N>::kMaxK)
    throw std::runtime_error("the trained model has more Gaussians than the test's view holds");
  m->view = bmds::view_as<typename TrainedModel<N>::View>(m->packed.view());
  return m;
}

}  // namespace bmds::fw::test
