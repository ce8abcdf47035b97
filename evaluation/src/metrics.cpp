#include "bmds/evaluation/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace bmds::evaluation {
namespace {

void check_pair(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const char* what,
                bool same_length) {
  if (a.cols() == 0 || b.cols() == 0 || a.rows() != b.rows() ||
      (same_length && a.cols() != b.cols())) {
    throw std::invalid_argument(std::string(what) + ": inputs must be non-empty, same dimension" +
                                (same_length ? " and same length" : ""));
  }
}

}  // namespace

double ebar_term(const Eigen::VectorXd& v, const Eigen::VectorXd& w, const EbarWeights& p) {
  const double cos_like = v.dot(w) / (v.norm() * w.norm() + p.eps);
  const double dir = 1.0 - cos_like;
  return p.r * dir * dir + p.q * (v - w).squaredNorm() / (v.squaredNorm() + p.eps);
}

double ebar_mean_of_roots(const Eigen::MatrixXd& demo_vel, const Eigen::MatrixXd& model_vel,
                          const EbarWeights& p) {
  check_pair(demo_vel, model_vel, "e_bar", true);
  double sum = 0.0;
  int used = 0;
  for (Eigen::Index t = 0; t < demo_vel.cols(); ++t) {
    if (demo_vel.col(t).norm() < p.min_speed) continue;
    sum += std::sqrt(ebar_term(demo_vel.col(t), model_vel.col(t), p));
    ++used;
  }
  if (used == 0) throw std::invalid_argument("e_bar: no sample reaches min_speed");
  return sum / used;
}

double ebar_root_of_mean(const Eigen::MatrixXd& demo_vel, const Eigen::MatrixXd& model_vel,
                         const EbarWeights& p) {
  check_pair(demo_vel, model_vel, "e_bar", true);
  double sum = 0.0;
  int used = 0;
  for (Eigen::Index t = 0; t < demo_vel.cols(); ++t) {
    if (demo_vel.col(t).norm() < p.min_speed) continue;
    sum += ebar_term(demo_vel.col(t), model_vel.col(t), p);
    ++used;
  }
  if (used == 0) throw std::invalid_argument("e_bar: no sample reaches min_speed");
  return std::sqrt(sum / used);
}

double velocity_rmse(const Eigen::MatrixXd& demo_vel, const Eigen::MatrixXd& model_vel) {
  check_pair(demo_vel, model_vel, "velocity RMSE", true);
  return std::sqrt((demo_vel - model_vel).colwise().squaredNorm().mean());
}

double velocity_rmse_lasa(const Eigen::MatrixXd& demo_vel, const Eigen::MatrixXd& model_vel) {
  check_pair(demo_vel, model_vel, "velocity RMSE", true);
  return (demo_vel - model_vel).colwise().norm().mean() /
         std::sqrt(static_cast<double>(demo_vel.rows()));
}

double cosine_error(const Eigen::MatrixXd& demo_vel, const Eigen::MatrixXd& model_vel) {
  check_pair(demo_vel, model_vel, "e_dot", true);
  double sum = 0.0;
  int used = 0;
  for (Eigen::Index t = 0; t < demo_vel.cols(); ++t) {
    const double norms = demo_vel.col(t).norm() * model_vel.col(t).norm();
    if (!(norms > 0.0)) continue;  // the direction of a zero vector is undefined
    sum += std::abs(1.0 - demo_vel.col(t).dot(model_vel.col(t)) / norms);
    ++used;
  }
  return used > 0 ? sum / used : 0.0;
}

// Classic DTW recursion D(i,j) = c(i,j) + min(D(i-1,j), D(i,j-1), D(i-1,j-1)) over two rolling
// rows; the path length rides along with the chosen predecessor (ties: diagonal first).
DtwResult dtw_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  check_pair(a, b, "DTW", false);
  const Eigen::Index n = a.cols(), m = b.cols();
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd prev = Eigen::VectorXd::Constant(m + 1, inf), cur(m + 1);
  Eigen::VectorXi prev_len = Eigen::VectorXi::Zero(m + 1), cur_len(m + 1);
  for (Eigen::Index i = 1; i <= n; ++i) {
    cur[0] = inf;
    cur_len[0] = 0;
    for (Eigen::Index j = 1; j <= m; ++j) {
      const Eigen::Index uj = j;
      const double cost = (a.col(i - 1) - b.col(j - 1)).norm();
      // D(0,0) = 0 is the start (kept out of the arrays: GCC's -Wnull-dereference misfires).
      double best = (i == 1 && j == 1) ? 0.0 : prev[uj - 1];
      int len = (i == 1 && j == 1) ? 0 : prev_len[uj - 1];
      if (prev[uj] < best) {
        best = prev[uj];
        len = prev_len[uj];
      }
      if (cur[uj - 1] < best) {
        best = cur[uj - 1];
        len = cur_len[uj - 1];
      }
      cur[uj] = cost + best;
      cur_len[uj] = len + 1;
    }
    std::swap(prev, cur);
    std::swap(prev_len, cur_len);
  }
  DtwResult out;
  out.cumulative = prev[m];
  out.path_length = prev_len[m];
  return out;
}

double swept_error_area(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  check_pair(a, b, "swept error area", true);
  if (a.rows() != 2) throw std::invalid_argument("swept error area: defined for 2-D paths only");
  double area = 0.0;
  for (Eigen::Index t = 0; t + 1 < a.cols(); ++t) {
    // Shoelace over the quadrilateral a_t -> a_t+1 -> b_t+1 -> b_t.
    const Eigen::Vector2d p[4] = {a.col(t), a.col(t + 1), b.col(t + 1), b.col(t)};
    double twice = 0.0;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d& u = p[k];
      const Eigen::Vector2d& w = p[(k + 1) % 4];
      twice += u.x() * w.y() - w.x() * u.y();
    }
    area += 0.5 * std::abs(twice);
  }
  return area;
}

// Eiter & Mannila's recursion c(i,j) = max(d(i,j), min(c(i-1,j), c(i-1,j-1), c(i,j-1))).
double frechet_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  check_pair(a, b, "Frechet distance", false);
  const Eigen::Index n = a.cols(), m = b.cols();
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd prev = Eigen::VectorXd::Constant(m, inf), cur(m);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < m; ++j) {
      const Eigen::Index uj = j;
      const double dist = (a.col(i) - b.col(j)).norm();
      double before;
      if (i == 0 && j == 0) {
        before = 0.0;
      } else {
        before = inf;
        if (i > 0) before = std::min(before, prev[uj]);
        if (j > 0) before = std::min(before, cur[uj - 1]);
        if (i > 0 && j > 0) before = std::min(before, prev[uj - 1]);
      }
      cur[uj] = std::max(dist, before);
    }
    std::swap(prev, cur);
  }
  return prev[m - 1];
}

Eigen::MatrixXd resample_linear(const Eigen::MatrixXd& path, int count) {
  if (path.cols() == 0 || count < 1) throw std::invalid_argument("resample: empty input");
  Eigen::MatrixXd out(path.rows(), count);
  const double last = static_cast<double>(path.cols() - 1);
  for (int i = 0; i < count; ++i) {
    const double s = count == 1 ? 0.0 : last * i / (count - 1);
    const Eigen::Index lo = std::min(static_cast<Eigen::Index>(std::floor(s)), path.cols() - 1);
    const Eigen::Index hi = std::min(lo + 1, path.cols() - 1);
    const double frac = s - static_cast<double>(lo);
    out.col(i) = (1.0 - frac) * path.col(lo) + frac * path.col(hi);
  }
  return out;
}

}  // namespace bmds::evaluation
