#include "bmds/model/mixture_density.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bmds/runtime/evaluate.hpp"
#include "bmds/runtime/portable_exp.hpp"

namespace bmds::model {

double log_mixture_density(const double* log_n, int num_k, double* weights) {
  const double top = *std::max_element(log_n, log_n + num_k);
  if (!(top > -std::numeric_limits<double>::infinity())) {
    if (weights != nullptr) std::fill(weights, weights + num_k, 0.0);
    return top;
  }
  double sum = 0.0;
  for (int k = 0; k < num_k; ++k) {
    const double gap = log_n[k] - top;
    const double h = gap < kNegligibleLogTerm<double> ? 0.0 : portable_exp(gap);
    if (weights != nullptr) weights[k] = h;
    sum += h;
  }
  return top + std::log(sum) - std::log(static_cast<double>(num_k));
}

}  // namespace bmds::model
