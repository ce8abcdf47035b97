// Where each Gaussian's samples come from. Demos that follow one pattern give the paper's one
// chain G^1 ... G^K over the aligned indices. Demos that follow several (the pattern groups)
// give a tree (EXTENSION, docs/interpretation.md): G^1, fitted on every demo's last samples, and
// one chain per group from it to that group's starts, fitted on the group's demos only.
// Chain c numbers its aligned indices t as c * T + t, so that a Gaussian's sample range stays
// a unique identity across chains (the trainer keys its caches and verdicts by it).
#pragma once

#include <utility>
#include <vector>

#include "bmds/model/model_file.hpp"

namespace bmds::trainer {

using SampleRange = std::pair<int, int>;  ///< 0-based layout indices, inclusive

struct ChainLayout {
  int num_samples = 0;                   ///< T, the aligned samples per demo
  std::vector<std::vector<int>> chains;  ///< the demos (0-based, ascending) of each chain

  bool single() const { return chains.size() <= 1; }
  int chain_of(int index) const { return index / num_samples; }
  int offset(int chain) const { return chain * num_samples; }
  /// The demos a Gaussian on `range` is fitted on: every demo for G^1 (its range starts at 0)
  /// and for a single chain, else its chain's; null means every demo.
  const std::vector<int>* demos_of(const SampleRange& range) const;
  /// parents[k] of Gaussians in layout order (G^1, then each chain from G^1 to its start):
  /// the previous Gaussian of the same chain, or G^1. Empty for a single chain.
  std::vector<int> parents(const std::vector<model::GaussianRecord>& gaussians) const;
  /// Whether Gaussians i and i + 1 may merge: neighbours on one chain. G^1 of a tree merges with
  /// none of its children, since every chain shares it.
  bool mergeable(const std::vector<model::GaussianRecord>& gaussians, int i) const;
};

/// Every demo on one chain.
ChainLayout one_chain(int num_demos, int num_samples);

/// The layout without demo `left_out`, the demos after it renumbered; false when its chain
/// would be left with no demo.
bool without_demo(const ChainLayout& layout, int left_out, ChainLayout& out);

}  // namespace bmds::trainer
