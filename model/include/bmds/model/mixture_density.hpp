// log p(x) of Eq. 4 from the log densities of the Gaussians: the one log-sum-exp of the
// offline code, on the runtime's exp.
#pragma once

namespace bmds::model {

/// log p(x) = l_max + log(sum_k exp(l_k - l_max)) - log K (Eq. 4, equal weights 1/K), from
/// l_k = log N_k(x) for every Gaussian. The exponentials are the runtime's portable_exp, and
/// terms more than kNegligibleLogTerm below l_max are left out, as the runtime's in_domain does
/// when it decides D: the trainer's delta and the runtime's D come from the same sum. When
/// `weights` is not null it receives exp(l_k - l_max) for every k (0 for a term left out).
/// -inf when every density underflowed.
double log_mixture_density(const double* log_n, int num_k, double* weights = nullptr);

}  // namespace bmds::model
