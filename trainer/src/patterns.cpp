#include "bmds/trainer/patterns.hpp"

#include <numeric>
#include <sstream>

namespace bmds::trainer {

Eigen::MatrixXd direction_similarity(const AlignedDemos& aligned) {
  const int n = aligned.num_demos;
  Eigen::MatrixXd sim = Eigen::MatrixXd::Identity(n, n);
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      double sum = 0.0;
      for (int t = 1; t < aligned.num_samples; ++t) {  // the target sample has no direction
        const Eigen::VectorXd va = aligned.vel[static_cast<size_t>(t)].col(a);
        const Eigen::VectorXd vb = aligned.vel[static_cast<size_t>(t)].col(b);
        const double norms = va.norm() * vb.norm();
        sum += norms > 0.0 ? va.dot(vb) / norms : 0.0;
      }
      sim(a, b) = sim(b, a) = sum / (aligned.num_samples - 1);
    }
  }
  return sim;
}

std::vector<std::vector<int>> pattern_groups(const Eigen::MatrixXd& similarity, double threshold) {
  const int n = static_cast<int>(similarity.rows());
  std::vector<int> group(static_cast<size_t>(n));
  std::iota(group.begin(), group.end(), 0);
  // Union-find with path halving: link every pair above the threshold.
  auto root = [&](int i) {
    while (group[static_cast<size_t>(i)] != i) {
      group[static_cast<size_t>(i)] = group[static_cast<size_t>(group[static_cast<size_t>(i)])];
      i = group[static_cast<size_t>(i)];
    }
    return i;
  };
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (similarity(a, b) >= threshold) group[static_cast<size_t>(root(b))] = root(a);
    }
  }
  std::vector<std::vector<int>> out;
  std::vector<int> index_of(static_cast<size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    const int r = root(i);
    if (index_of[static_cast<size_t>(r)] < 0) {
      index_of[static_cast<size_t>(r)] = static_cast<int>(out.size());
      out.emplace_back();
    }
    out[static_cast<size_t>(index_of[static_cast<size_t>(r)])].push_back(i);
  }
  return out;
}

std::string describe_groups(const std::vector<std::vector<int>>& groups) {
  std::ostringstream os;
  for (size_t g = 0; g < groups.size(); ++g) {
    os << (g ? " {" : "{");
    for (size_t i = 0; i < groups[g].size(); ++i) os << (i ? "," : "") << groups[g][i];
    os << "}";
  }
  return os.str();
}

}  // namespace bmds::trainer
