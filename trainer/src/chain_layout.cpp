#include "bmds/trainer/chain_layout.hpp"

#include <numeric>

namespace bmds::trainer {

const std::vector<int>* ChainLayout::demos_of(const SampleRange& range) const {
  if (single() || range.first == 0) return nullptr;
  return &chains[static_cast<size_t>(chain_of(range.first))];
}

std::vector<int> ChainLayout::parents(const std::vector<model::GaussianRecord>& gaussians) const {
  if (single()) return {};
  std::vector<int> out(gaussians.size(), -1);
  for (size_t k = 1; k < gaussians.size(); ++k) {
    const bool same =
        chain_of(gaussians[k].first_sample - 1) == chain_of(gaussians[k - 1].first_sample - 1);
    out[k] = same ? static_cast<int>(k) - 1 : 0;
  }
  return out;
}

bool ChainLayout::mergeable(const std::vector<model::GaussianRecord>& gaussians, int i) const {
  if (i < 0 || static_cast<size_t>(i) + 1 >= gaussians.size()) return false;
  if (single()) return true;
  const size_t at = static_cast<size_t>(i);
  return i > 0 &&
         chain_of(gaussians[at].first_sample - 1) == chain_of(gaussians[at + 1].first_sample - 1);
}

ChainLayout one_chain(int num_demos, int num_samples) {
  std::vector<int> all(static_cast<size_t>(num_demos));
  std::iota(all.begin(), all.end(), 0);
  return ChainLayout{num_samples, {all}};
}

bool without_demo(const ChainLayout& layout, int left_out, ChainLayout& out) {
  out = ChainLayout{layout.num_samples, {}};
  for (const std::vector<int>& chain : layout.chains) {
    std::vector<int> kept;
    for (int demo : chain) {
      if (demo != left_out) kept.push_back(demo > left_out ? demo - 1 : demo);
    }
    if (kept.empty()) return false;
    out.chains.push_back(std::move(kept));
  }
  return true;
}

}  // namespace bmds::trainer
