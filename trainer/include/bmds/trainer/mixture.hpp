// A candidate model during training: its Gaussians, packed for the runtime evaluator, with
// the domain threshold of Eq. 10 (delta = alpha * min of p over the training points).
#pragma once

#include <vector>

#include "bmds/model/model_file.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/trainer/density_table.hpp"

namespace bmds::trainer {

struct Mixture {
  std::vector<model::GaussianRecord> gaussians;  ///< G^1 ... G^K, with G^1's bias already set
  model::PackedModel packed;
  double delta = 0.0;
  std::vector<int> parents;  ///< the tree (ModelFile::parents); empty: one chain
  model::PackedView view() const { return packed.view(); }
  int size() const { return static_cast<int>(gaussians.size()); }
};

/// Packs the Gaussians for `field` and sets delta from the training points (the aligned
/// samples). For a smooth field, G^1's bias is then re-solved so that f(0) = 0 (condition (a)):
/// G^1's bias on entry is the paper's pair construction. `parents`: the tree (empty: a chain).
Mixture assemble(std::vector<model::GaussianRecord> gaussians, double alpha, DensityTable& training,
                 const model::FieldSpec& field = {}, std::vector<int> parents = {});

}  // namespace bmds::trainer
