#include "bmds/trainer/stability.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "bmds/model/condition_b.hpp"
#include "bmds/model/mixture_density.hpp"
#include "bmds/runtime/evaluate.hpp"
#include "bmds/trainer/parallel_parts.hpp"
#include "bmds/trainer/random.hpp"

namespace bmds::trainer {
namespace {

constexpr double kTolerance = 1e-9;  // relative band around 0 that counts as "on the boundary"

// Classifies value > 0 (required) against its scale; returns value / scale.
double tally(ConditionCount& count, double value, double scale) {
  ++count.checked;
  const double relative = scale > 0.0 ? value / scale : -1.0;
  if (value > kTolerance * scale) return relative;
  if (value >= -kTolerance * scale && scale > 0.0) {
    ++count.boundary;
  } else {
    ++count.failed;
  }
  return relative;
}

using Vec = model::PackedState;

// y = W^k v (W lower triangular, row-major), for v = x - mu_x^k or v = f.
template <typename View>
void apply_inv_chol(const View& view, int k, const double* v, double* y) {
  const int d = view.dim;
  const double* w = view.inv_chol + k * d * d;
  for (int i = 0; i < d; ++i) {
    double acc = 0.0;
    for (int j = 0; j <= i; ++j) acc += w[i * d + j] * v[j];
    y[i] = acc;
  }
}

// log N_k for every k at x, log p, and the gradient of log p:
// sum_k h_k (-(Sxx^k)^-1 (x - mu_x^k)) / sum_k h_k with h_k = N_k / N_max (`weights`).
template <typename View>
double log_p_and_gradient(const View& view, const Vec& x, double* log_n, double* weights,
                          Vec& gradient) {
  const int d = view.dim;
  const int num_k = view.num_gaussians;
  for (int k = 0; k < num_k; ++k) log_n[k] = log_density(view, k, x.data());
  const double log_p = model::log_mixture_density(log_n, num_k, weights);
  double sum = 0.0;
  gradient.setZero(d);
  double diff[kMaxDim], y[kMaxDim];
  for (int k = 0; k < num_k; ++k) {
    const double h = weights[k];
    if (h == 0.0) continue;  // negligible: left out of p as well
    sum += h;
    for (int i = 0; i < d; ++i) diff[i] = x[i] - view.mu_x[k * d + i];
    apply_inv_chol(view, k, diff, y);
    const double* w = view.inv_chol + k * d * d;
    for (int j = 0; j < d; ++j) {  // W^T y
      double acc = 0.0;
      for (int i = j; i < d; ++i) acc += w[i * d + j] * y[i];
      gradient[j] -= h * acc;
    }
  }
  gradient /= sum;
  return log_p;
}

// Index of each Gaussian by its first sample (a stable identity across merges).
std::vector<int> index_by_first_sample(const Mixture& model) {
  int last = 0;
  for (const model::GaussianRecord& g : model.gaussians) last = std::max(last, g.first_sample);
  std::vector<int> index(static_cast<size_t>(last) + 1, -1);
  for (size_t k = 0; k < model.gaussians.size(); ++k)
    index[static_cast<size_t>(model.gaussians[k].first_sample)] = static_cast<int>(k);
  return index;
}

// -1: no Gaussian starts at that sample (it was merged into the one before it).
int index_of_id(const std::vector<int>& index, int id) {
  return id >= 0 && static_cast<size_t>(id) < index.size() ? index[static_cast<size_t>(id)] : -1;
}

// The nearest Gaussian at point p after a merge, from the one before it (`unchanged`, not merged)
// and the merged one: the other densities did not change and were lower (or equal at a higher
// index), so nearest_gaussian() over all of them gives the same (ties: the lowest index).
int nearer(const std::vector<const Eigen::VectorXd*>& columns, Eigen::Index p, int unchanged,
           int merged) {
  const double a = (*columns[static_cast<size_t>(unchanged)])[p];
  const double b = (*columns[static_cast<size_t>(merged)])[p];
  return b > a || (b == a && merged < unchanged) ? merged : unchanged;
}

// One part's (b) pass over check points: its counts, and the running sum of its new failures
// minus the earlier failures it re-evaluated (the total of a loop over every point is the
// initial count plus these sums in part order).
struct PartOfB {
  ConditionCount b;
  long rim = 0;
  double worst = 0.0;
  std::string first_failure;
  long delta = 0;                                ///< the running sum at the part's end
  long peak = std::numeric_limits<long>::min();  ///< its largest value at a new failure
  bool over = false;                             ///< stopped: the count exceeds the budget
};

// The (b) pass of check_core over a range of check points. A merge's check (previous and scope
// set) re-evaluates only the points the merge can affect.
struct PointsPass {
  const Mixture& model;
  const DensityTable& table;
  std::vector<const Eigen::VectorXd*> columns;
  double tiny;
  const MeshVerdicts* previous;
  const MergeScope* scope;
  MeshVerdicts* out;
  std::vector<int> index_of;  ///< with previous: the model's Gaussians by first sample
  long stop_above = 0;        ///< a count of (b) failures above this stops the pass
  mutable std::atomic<bool> stop{false};

  // `kept`: the failures before the range (known to the first part only; -1 otherwise). A part
  // stops once the failures it proves exceed stop_above: its own new ones always count, and
  // the total is at least them.
  template <typename View>
  void run(const View& v, const View& core_view, long begin, long end, long kept,
           PartOfB& part) const {
    std::vector<double> log_n(static_cast<size_t>(model.size()));
    for (Eigen::Index p = begin; p < end && !stop; ++p) {
      const long failed_before = part.b.failed;
      check_point(v, core_view, p, log_n.data(), part);
      if (part.b.failed == failed_before) continue;
      const long proved = kept >= 0 ? kept + part.delta : part.b.failed;
      if (proved > stop_above) {
        part.over = true;
        stop = true;
      }
    }
  }

  template <typename View>
  void check_point(const View& v, const View& core_view, Eigen::Index p, double* log_n,
                   PartOfB& part) const {
    const size_t at = static_cast<size_t>(p);
    const int num_k = model.size();
    bool gathered = false;
    const auto all_densities = [&] {
      if (!gathered) gather(columns, p, log_n);
      gathered = true;
      return log_n;
    };
    const int before =
        previous && scope->merged >= 0 ? index_of_id(index_of, previous->nearest_id[at]) : -1;
    const int nearest = before >= 0 && before != scope->merged
                            ? nearer(columns, p, before, scope->merged)
                            : nearest_gaussian(all_densities(), num_k);
    const int id = model.gaussians[static_cast<size_t>(nearest)].first_sample;
    const double log_max = (*columns[static_cast<size_t>(nearest)])[p];
    const auto domain = [&](const auto& of) {
      const int decided = domain_by_max(of, log_max);
      return decided >= 0 ? decided == 1 : in_domain(of, all_densities(), nearest);
    };
    const bool inside = domain(v);
    const bool core = inside && domain(core_view);
    const unsigned char zone = core ? 2 : inside ? 1 : 0;
    if (out) {
      out->nearest_id[at] = id;
      out->zone[at] = zone;
    }
    if (previous) {
      if (id == previous->nearest_id[at] && !scope->contains(nearest) &&
          zone == previous->zone[at]) {
        if (out) out->failed[at] = previous->failed[at];
        return;  // same nearest Gaussian, same pair, same zone of D: the verdict stands
      }
      part.delta -= previous->failed[at];
    }
    if (!inside) return;
    // DEVIATION (docs/interpretation.md): in D's rim, beyond every training point, the
    // trajectories are governed by the edge of D ((d1), (d2), the convergence check), not (b).
    if (!core) {
      ++part.rim;
      return;
    }
    const Vec x = table.points().col(p);
    const auto ev = evaluate_with_log_densities(v, x.data(), all_densities());
    if (subregion_of(ev).lower == 0 && x.norm() <= tiny) return;
    const long failed_before = part.b.failed;
    // kSmooth: f in Eq. 10's subregion at x, or else every subregion taking part in the blend.
    Subregion worst;
    const auto b = model::field_condition_b(v, x.data(), all_densities(), ev, kTolerance, &worst);
    const double relative = tally(part.b, b.value, b.scale);
    if (part.b.failed == failed_before) return;
    ++part.delta;
    part.peak = std::max(part.peak, part.delta);
    if (out) out->failed[at] = 1;
    part.worst = std::min(part.worst, relative);
    if (part.first_failure.empty()) {
      std::ostringstream os;
      os << "(b): in Omega^" << worst.lower + 1 << " at xi = (" << x.transpose() << "), f = ("
         << ev.velocity.transpose() << ")";
      part.first_failure = os.str();
    }
  }
};

// The parts in order, as one loop over every point: the counts add up, the first failure is the
// first part's that has one. Returns whether the failures exceed `stop_above` at some point of
// the loop (then result.b.failed is a count above it, and the rest of the result is partial).
bool combine(const std::vector<PartOfB>& parts, long kept, long stop_above,
             StabilityResult& result) {
  long running = kept;
  bool over = false;
  for (const PartOfB& part : parts) {
    over = over || part.over ||
           (part.peak != std::numeric_limits<long>::min() && running + part.peak > stop_above);
    running += part.delta;
    result.b.checked += part.b.checked;
    result.b.boundary += part.b.boundary;
    result.b_rim_points += part.rim;
    result.b_worst = std::min(result.b_worst, part.worst);
    if (result.first_failure.empty()) result.first_failure = part.first_failure;
  }
  // The total: the failures before the pass, less those it re-evaluated, plus its new ones.
  result.b.failed = over ? std::max(running, stop_above + 1) : running;
  return over;
}

}  // namespace

model::PackedState motion_direction(const Mixture& model, Subregion region,
                                    const model::PackedState& x) {
  const int d = model.packed.dim;
  if (region.lower == 0) return -x;
  if (region.upper < 0)
    return Eigen::Map<const Eigen::VectorXd>(model.packed.normal.data() + region.lower * d, d);
  const Eigen::Map<const Eigen::VectorXd> lo(model.packed.mu_x.data() + region.lower * d, d);
  const Eigen::Map<const Eigen::VectorXd> hi(model.packed.mu_x.data() + region.upper * d, d);
  return lo - hi;
}

StabilityChecker::StabilityChecker(CheckSet set, const TrainParameters& params, double diag,
                                   double v_max)
    : set_(std::move(set)), table_(set_.points), params_(params), diag_(diag), v_max_(v_max) {}

StabilityResult StabilityChecker::check_core(const Mixture& model, const std::vector<int>& planes,
                                             bool stop_at_failure, long b_budget,
                                             const MeshVerdicts* previous, const MergeScope* scope,
                                             MeshVerdicts* out) {
  StabilityResult result;
  const model::PackedView view = model.view();
  const int d = view.dim;

  // (e) the symmetric part of A^1 is negative definite.
  const Eigen::MatrixXd& a1 = model.gaussians.front().A;
  result.a1_max_sym_eig =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (a1 + a1.transpose()))
          .eigenvalues()
          .maxCoeff();
  result.e_holds = result.a1_max_sym_eig < 0.0;
  if (!result.e_holds) {
    result.first_failure = "(e): sym(A^1) has eigenvalue " + std::to_string(result.a1_max_sym_eig);
    if (stop_at_failure) return result;
  }

  // (a) f(0) = 0: the target lies in Omega^1 and in D, and the pair's blend vanishes there.
  {
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(d);
    const auto ev = evaluate_centred(view, zero.data());
    result.a_residual = ev.velocity.norm();
    result.a_holds = ev.status == Status::kOk && ev.in_domain && ev.region == 1 &&
                     result.a_residual <= 1e-12 * v_max_;
    if (!result.a_holds && result.first_failure.empty()) {
      std::ostringstream os;
      os << "(a): at the target region " << ev.region << (ev.in_domain ? " in D" : " outside D")
         << ", |f(0)| = " << result.a_residual;
      result.first_failure = os.str();
      if (stop_at_failure) return result;
    }
  }

  // (b) on the check points inside D, in parts on every core (combined as one loop would).
  const bool incremental = previous != nullptr && scope != nullptr;
  PointsPass pass{model,
                  table_,
                  table_.columns(model.gaussians, model.packed),
                  1e-12 * diag_,
                  incremental ? previous : nullptr,
                  scope,
                  out,
                  incremental ? index_by_first_sample(model) : std::vector<int>{}};
  if (out) {
    out->nearest_id.assign(static_cast<size_t>(table_.size()), -1);
    out->zone.assign(static_cast<size_t>(table_.size()), 0);
    out->failed.assign(static_cast<size_t>(table_.size()), 0);
  }
  const long kept = pass.previous ? previous->failed_count : 0;  // before any is re-evaluated
  pass.stop_above = stop_at_failure ? b_budget : std::numeric_limits<long>::max();
  std::vector<PartOfB> parts(static_cast<size_t>(parts_for(table_.size(), 2048, threads_)));
  model::with_static_dim(view, [&](const auto& v) {
    // delta = alpha x min p over the training points: D's core starts at b_core x min p.
    auto core_view = v;
    core_view.log_delta_k += std::log(params_.b_core.value_or(params_.alpha) / params_.alpha);
    for_parts(table_.size(), static_cast<int>(parts.size()), [&](int i, long begin, long end) {
      pass.run(v, core_view, begin, end, i == 0 ? kept : -1, parts[static_cast<size_t>(i)]);
    });
  });
  if (combine(parts, kept, pass.stop_above, result)) return result;  // (b) over the budget
  if (out) out->failed_count = result.b.failed;

  check_planes(model, planes, stop_at_failure, result);
  return result;
}

// (c) on the hyperplanes: points drawn from N(mu_x^k, Sxx^k), projected onto Phi^k; seeded by
// the Gaussian's sample range so that an unchanged Gaussian is checked on the same points. Then
// the added plane points, projected onto every plane: a merge anywhere moves delta, and with it
// the part of a plane far from the merge where (c) applies.
void StabilityChecker::check_planes(const Mixture& model, const std::vector<int>& planes,
                                    bool stop_at_failure, StabilityResult& result) const {
  const int d = model.view().dim;
  const int num_k = model.size();
  std::vector<double> log_n(static_cast<size_t>(num_k));
  std::vector<int> ks = planes;
  if (ks.empty()) {
    ks.resize(static_cast<size_t>(num_k - 1));
    std::iota(ks.begin(), ks.end(), 1);
  }
  const auto on_plane = [&](int k, Eigen::VectorXd z) -> Eigen::VectorXd {
    const model::GaussianRecord& g = model.gaussians[static_cast<size_t>(k)];
    z -= g.v.dot(z) * g.v;
    return g.mu.head(d) + z;
  };
  for (int k : ks) {
    if (k < 1 || k >= num_k) continue;
    const model::GaussianRecord& g = model.gaussians[static_cast<size_t>(k)];
    const Eigen::MatrixXd lower = g.sigma.topLeftCorner(d, d).llt().matrixL();
    Random rng(set_.seed ^ (static_cast<std::uint64_t>(g.first_sample) << 32) ^
               static_cast<std::uint64_t>(g.last_sample));
    for (int n = 0; n < params_.plane_points; ++n) {
      Eigen::VectorXd u(d);
      for (int i = 0; i < d; ++i) u[i] = 1.5 * rng.normal();
      if (check_plane_point(model, k, on_plane(k, lower * u), log_n, result) && stop_at_failure)
        return;
    }
  }
  for (int k = 1; k < num_k && !plane_added_.empty(); ++k) {
    const Eigen::VectorXd mu = model.gaussians[static_cast<size_t>(k)].mu.head(d);
    for (const Eigen::VectorXd& x : plane_added_) {
      if (check_plane_point(model, k, on_plane(k, x - mu), log_n, result) && stop_at_failure)
        return;
    }
  }
}

// (c) at x on Phi^k where G^k is the nearest Gaussian and x is in D (elsewhere it does not
// apply); `log_n` is scratch for the K log densities. Returns whether it failed there and is the
// result's first failure (a check that stops at failures stops there).
bool StabilityChecker::check_plane_point(const Mixture& model, int k, const Eigen::VectorXd& x,
                                         std::vector<double>& log_n,
                                         StabilityResult& result) const {
  const model::PackedView view = model.view();
  const int d = view.dim;
  const int num_k = model.size();
  const model::GaussianRecord& g = model.gaussians[static_cast<size_t>(k)];
  for (int j = 0; j < num_k; ++j) log_n[static_cast<size_t>(j)] = log_density(view, j, x.data());
  const int nearest = nearest_gaussian(log_n.data(), num_k);
  if (nearest != k || !in_domain(view, log_n.data(), nearest)) return false;  // not active here
  Eigen::VectorXd f(d), f_other(d);
  const long failed_before = result.c.failed;
  // kSmooth too: on Phi^k G^k drives only the pair before it (the one-sided plane blend). G^k
  // (k > 0) is on a chain: one child at most.
  const size_t at = static_cast<size_t>(k);
  const Subregion before{k, model.packed.first_child[at]}, past{model.packed.parent[at], k};
  region_velocity(view, before, x.data(), log_n.data(), f.data());
  region_velocity(view, past, x.data(), log_n.data(), f_other.data());
  tally(result.c, g.v.dot(f), f.norm());
  tally(result.c_other_side, g.v.dot(f_other), f_other.norm());
  if (result.c.failed == failed_before) return false;
  if (result.c_failed_planes.empty() || result.c_failed_planes.back() != k)
    result.c_failed_planes.push_back(k);
  result.c_failures.push_back(x);
  if (!result.first_failure.empty()) return false;
  std::ostringstream os;
  os << "(c): on Phi^" << k + 1 << " at xi = (" << x.transpose() << "), v.f = " << g.v.dot(f);
  result.first_failure = os.str();
  return true;
}

void StabilityChecker::add_plane_points(const std::vector<Eigen::VectorXd>& points) {
  plane_added_.insert(plane_added_.end(), points.begin(), points.end());
}

std::vector<Eigen::VectorXd> StabilityChecker::failing_plane_points(const Mixture& model) const {
  StabilityResult result;
  check_planes(model, {}, false, result);
  return result.c_failures;
}

void StabilityChecker::add_points(const Eigen::MatrixXd& points) {
  if (points.cols() == 0) return;
  Eigen::MatrixXd joined(set_.points.rows(), set_.points.cols() + points.cols());
  joined << set_.points, points;
  set_.points = joined;
  set_.added += points.cols();
  table_ = DensityTable(set_.points);
}

Eigen::MatrixXd StabilityChecker::failing_points(const Mixture& model) {
  MeshVerdicts verdicts;
  check_core(model, {}, false, 0, nullptr, nullptr, &verdicts);
  std::vector<Eigen::Index> failed;
  for (size_t p = 0; p < verdicts.failed.size(); ++p) {
    if (verdicts.failed[p]) failed.push_back(static_cast<Eigen::Index>(p));
  }
  Eigen::MatrixXd out(set_.points.rows(), static_cast<Eigen::Index>(failed.size()));
  for (size_t i = 0; i < failed.size(); ++i)
    out.col(static_cast<Eigen::Index>(i)) = set_.points.col(failed[i]);
  return out;
}

EdgeVerdicts StabilityChecker::edge_seeds(const Mixture& model, int count) {
  if (model.packed.field.smooth) return band_points(model, count);
  const auto columns = table_.columns(model.gaussians, model.packed);
  const int num_k = model.size();
  const double log_delta = std::log(model.delta);
  std::vector<double> log_n(static_cast<size_t>(num_k));
  std::vector<std::pair<double, Eigen::Index>> gap;
  gap.reserve(static_cast<size_t>(table_.size()));
  for (Eigen::Index p = 0; p < table_.size(); ++p) {
    gather(columns, p, log_n.data());
    gap.emplace_back(std::abs(model::log_mixture_density(log_n.data(), num_k) - log_delta), p);
  }
  const size_t n = std::min(gap.size(), static_cast<size_t>(count));
  std::partial_sort(gap.begin(), gap.begin() + static_cast<std::ptrdiff_t>(n), gap.end());
  EdgeVerdicts edge;
  edge.points.resize(table_.points().rows(), static_cast<Eigen::Index>(n));
  for (size_t i = 0; i < n; ++i)
    edge.points.col(static_cast<Eigen::Index>(i)) = table_.points().col(gap[i].second);
  return edge;
}

void StabilityChecker::check_edge(const Mixture& model, EdgeVerdicts& edge, int newton_iterations,
                                  StabilityResult& result) const {
  if (model.packed.field.smooth) {  // no edge to slide on: the band's condition instead
    edge = band_points(model, static_cast<int>(edge.points.cols()));
    check_band(model, edge, result);
    result.d2 = result.g_local;
    return;
  }
  const model::PackedView view = model.view();
  const int d = view.dim;
  const int num_k = model.size();
  const double log_delta = std::log(model.delta);
  std::vector<double> log_n(static_cast<size_t>(num_k)), weights(log_n.size());
  Vec gradient(d);
  result.edge_points = 0;
  result.d2 = ConditionCount{};
  for (Eigen::Index p = 0; p < edge.points.cols(); ++p) {
    Vec x = edge.points.col(p);
    bool converged = false;
    for (int it = 0; it <= newton_iterations; ++it) {
      const double g =
          log_p_and_gradient(view, x, log_n.data(), weights.data(), gradient) - log_delta;
      if (std::abs(g) < 1e-7) {  // p within 1e-7 (relative) of delta
        converged = true;
        break;
      }
      if (it == newton_iterations) break;
      Vec step = (g / gradient.squaredNorm()) * gradient;
      const double limit = 0.25 * diag_;
      if (step.norm() > limit) step *= limit / step.norm();
      x -= step;
    }
    edge.points.col(p) = x;
    if (!converged || x.norm() <= 1e-12 * diag_) continue;
    ++result.edge_points;
    // Inside dynamics at the edge (as if in D) against the fallback A^1 xi outside.
    const int nearest = nearest_gaussian(log_n.data(), num_k);
    const Subregion region = subregion(view, x.data(), log_n.data(), nearest);
    Vec f_in(d), f_out(d);
    region_velocity(view, region, x.data(), log_n.data(), f_in.data());
    detail::affine(view, 0, x.data(), false, f_out.data());  // the fallback A^1 xi
    const double a = gradient.dot(f_in);                     // < 0: f leaves D
    const double b = gradient.dot(f_out);                    // > 0: A^1 xi enters D
    if (!(a < 0.0 && b > 0.0)) continue;                     // no sliding here
    const Vec sliding = (b * f_in - a * f_out) / (b - a);    // Filippov, tangent to the edge
    const Vec dir = motion_direction(model, region, x);
    tally(result.d2, sliding.dot(dir), sliding.norm() * dir.norm());
  }
}

EdgeVerdicts StabilityChecker::band_points(const Mixture& model, int count) const {
  // Radial samples of each G^k, round robin, at the Mahalanobis radius where N_k alone would
  // put log p at a uniform level within the band: log N_k - log K = log delta - w u, u in (0, 1).
  const model::PackedView view = model.view();
  const int d = view.dim;
  const int num_k = model.size();
  const double w = model.packed.field.band_width;
  const double log_delta = model.packed.log_delta_k - std::log(static_cast<double>(num_k));
  Random rng(set_.seed ^ 0xb4d5ULL);
  std::vector<Eigen::MatrixXd> lower;
  for (const model::GaussianRecord& g : model.gaussians)
    lower.push_back(g.sigma.topLeftCorner(d, d).llt().matrixL());
  EdgeVerdicts band;
  band.points.resize(d, count);
  for (int n = 0; n < count; ++n) {
    const int k = n % num_k;
    const model::GaussianRecord& g = model.gaussians[static_cast<size_t>(k)];
    const double level = log_delta - w * rng.uniform();
    const double r2 = 2.0 * (view.log_norm[k] - std::log(static_cast<double>(num_k)) - level);
    Eigen::VectorXd u(d);
    for (int i = 0; i < d; ++i) u[i] = rng.normal();
    band.points.col(n) = g.mu.head(d) + lower[static_cast<size_t>(k)] *
                                            (u.normalized() * std::sqrt(std::max(r2, 0.0)));
  }
  return band;
}

void StabilityChecker::check_edge_or_band(const Mixture& model, EdgeVerdicts& edge,
                                          int newton_iterations,
                                          const IntegrationSettings& integration,
                                          StabilityResult& result) const {
  if (!model.packed.field.smooth) {
    check_edge(model, edge, newton_iterations, result);
    return;
  }
  edge = band_points(model, static_cast<int>(edge.points.cols()));
  BandVerdicts stalled;
  check_band(model, edge, result, &stalled);
  const ConvergenceResult from = simulate(model, stalled.stalled, integration);
  result.d2 = ConditionCount{};
  result.d2.checked = result.g_local.checked;
  result.d2.failed = from.starts - from.converged;
  if (result.d2.failed > 0 && result.first_failure.empty()) {
    std::ostringstream os;
    os << "(g): the trajectory from the band point (" << from.failed.front().transpose()
       << ") does not reach the target";
    result.first_failure = os.str();
  }
}

void StabilityChecker::check_band(const Mixture& model, const EdgeVerdicts& band,
                                  StabilityResult& result, BandVerdicts* stalled) const {
  struct Part {
    long edge_points = 0;
    ConditionCount g;
    std::vector<Eigen::VectorXd> stalled;
  };
  const long n = band.points.cols();
  std::vector<Part> parts(static_cast<size_t>(parts_for(n, 256, threads_)));
  model::with_static_dim(model.view(), [&](const auto& view) {
    for_parts(n, static_cast<int>(parts.size()), [&](int part, long begin, long end) {
      Part& out = parts[static_cast<size_t>(part)];
      std::vector<double> log_n(static_cast<size_t>(model.size())), weights(log_n.size());
      Vec gradient(model.packed.dim);
      for (Eigen::Index p = begin; p < end; ++p) {
        const Vec x = band.points.col(p);
        const auto ev = evaluate_centred(view, x.data());
        if (!(ev.domain_weight > 0.0 && ev.domain_weight < 1.0)) continue;  // not in the band
        ++out.edge_points;
        log_p_and_gradient(view, x, log_n.data(), weights.data(), gradient);
        const auto& f = ev.velocity;
        // (g): along the chain as (b) in its subregion, towards the target (xi . f < 0) or into
        // D (grad log p . f > 0); any of them will do.
        const auto along = model::condition_b(view, subregion_of(ev), x.data(), f.data());
        const double towards = -x.dot(f) / (x.norm() * f.norm());
        const double inwards = gradient.dot(f) / (gradient.norm() * f.norm());
        const double chain = along.scale > 0.0 ? along.value / along.scale : -1.0;
        const double progress = f.norm() > 0.0 ? std::max({chain, towards, inwards}) : -1.0;
        const long failed_before = out.g.failed;
        tally(out.g, progress, 1.0);
        if (out.g.failed > failed_before) out.stalled.push_back(x);
      }
    });
  });
  result.edge_points = 0;
  result.g_local = ConditionCount{};
  for (const Part& part : parts) {  // in order: as one loop over the points
    result.edge_points += part.edge_points;
    result.g_local.checked += part.g.checked;
    result.g_local.failed += part.g.failed;
    result.g_local.boundary += part.g.boundary;
    if (stalled)
      stalled->stalled.insert(stalled->stalled.end(), part.stalled.begin(), part.stalled.end());
  }
}

}  // namespace bmds::trainer
