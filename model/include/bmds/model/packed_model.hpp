// A trained model packed into the runtime's flat layout (runtime/model_view.hpp), with the
// numerics folded offline: inverse Cholesky factors of Sxx^k and log-normalizers.
// Shared by the trainer (its checks evaluate this view), the model validator and the code
// generator (it prints it).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "bmds/model/model_file.hpp"
#include "bmds/runtime/model_view.hpp"

namespace bmds::model {

/// Capacity of the packed view: the trainer's initial model has one Gaussian per aligned index.
inline constexpr int kPackedMaxK = 2048;
using PackedView = ModelView<double, Eigen::Dynamic, kPackedMaxK>;
/// A state of at most kMaxDim entries that never touches the heap (hot loops of the checks).
using PackedState = StateVector<double, Eigen::Dynamic>;
/// The packed view of a 2-D model at that compile-time dimension.
using PlanarView = ModelView<double, 2, kPackedMaxK>;

/// fn(view) with the view at a compile-time dimension in 2-D (the handwriting shapes, where
/// training spends its time), else fn(view) itself: the evaluator's loops run in a fixed order,
/// so both give the same bits; the fixed one is unrolled.
template <typename Fn>
decltype(auto) with_static_dim(const PackedView& view, Fn&& fn) {
  if (view.dim == 2) return fn(view_as<PlanarView>(view));
  return fn(view);
}

struct PackedModel {
  int dim = 0;
  int num_gaussians = 0;
  std::vector<double> target, mu_x, inv_chol, log_norm, A, B, normal;
  double log_delta_k = 0.0;
  std::vector<int> parent, first_child, next_sibling;
  FieldSpec field;
  std::vector<double> plane_slope;
  std::vector<double> lyapunov;  ///< P row-major, empty when the field has none

  /// A view over this storage; valid while *this lives and is not modified.
  PackedView view() const;
  /// The Gaussians whose parent is G^k (0-based), in the tree's sibling order.
  std::vector<int> children(int k) const;
};

/// Packs Gaussians (G^1 first) with the domain threshold delta, the field's form and the tree
/// (`parents` as ModelFile::parents; empty: a chain). Throws std::invalid_argument when a
/// position covariance is not SPD, shapes disagree or `parents` is not a tree rooted at G^1.
PackedModel pack_model(const Eigen::VectorXd& target, const std::vector<GaussianRecord>& gaussians,
                       double delta, const FieldSpec& field = {},
                       const std::vector<int>& parents = {});

/// pack_model of everything a model file holds.
PackedModel pack_model(const ModelFile& model);

/// The log-density data of one Gaussian alone (used to update a packed model in place).
void pack_gaussian(const GaussianRecord& gaussian, int index, PackedModel& packed);

}  // namespace bmds::model
