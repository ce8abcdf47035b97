// Trains a BM model on generated demonstrations exactly as `bmds train FILE.csv` does (the CSV
// is written to a file and loaded by the trainer's loader, default options), and offers it to
// the controller as a fixed-dimension view (the vectors a generated header has).
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "bmds/firmware_sim/velocity_fields.hpp"
#include "bmds/model/atomic_write.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "bmds/trainer/train.hpp"

namespace bmds::fw::test {

template <int N>
struct TrainedModel {
  using View = bmds::ModelView<double, N, bmds::model::kPackedMaxK>;
  bmds::trainer::TrainingResult result;
  bmds::model::PackedModel packed;
  View view{};

  ModelViewField<View> field() const {
    ModelViewField<View> f;
    f.view = &view;
    return f;
  }
};

/// Writes `csv` to `file_name` (in the test's working directory), trains with default
/// parameters. Throws what the trainer throws.
template <int N>
std::unique_ptr<TrainedModel<N>> train_on_csv(const std::string& csv,
                                              const std::string& file_name) {
  bmds::model::write_file_atomically(file_name, csv);
  const bmds::trainer::Demonstrations demos =
      bmds::trainer::load_demonstrations({file_name}, bmds::trainer::LoadOptions{});
  std::remove(file_name.c_str());
  auto m = std::make_unique<TrainedModel<N>>();
  m->result = bmds::trainer::train(demos, bmds::trainer::TrainParameters{});
  const bmds::model::ModelFile& model = m->result.model;
  m->packed = bmds::model::pack_model(model);
  m->view = bmds::view_as<typename TrainedModel<N>::View>(m->packed.view());
  return m;
}

}  // namespace bmds::fw::test
