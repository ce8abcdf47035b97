#include "bmds/trainer/convergence.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "bmds/runtime/evaluate.hpp"
#include "bmds/trainer/check_set.hpp"
#include "bmds/trainer/random.hpp"

namespace bmds::trainer {

double stable_step(const Mixture& model, double cap_s) {
  const Eigen::MatrixXd& a1 = model.gaussians.front().A;
  const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(a1, false).eigenvalues();
  double dt = cap_s;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    const double re = std::abs(lambda[i].real());
    const double mag2 = std::norm(lambda[i]);
    if (mag2 > 0.0) dt = std::min(dt, re / mag2);  // half of the Euler stability bound
  }
  return dt;
}

IntegrationSettings integration_settings(const Mixture& model, const PreprocessedDemos& demos,
                                         const TrainParameters& params) {
  IntegrationSettings s;
  s.dt_s = stable_step(model, demos.mean_dt);
  s.max_time_s = params.convergence_time * demos.max_duration;
  s.radius = params.converge_radius * demos.diag;
  return s;
}

namespace {

// d <= 2: a grid (per_side points per axis) over the demo box x factor.
void add_grid_starts(const PreprocessedDemos& demos, double factor, int per_side,
                     std::vector<Eigen::VectorXd>& starts) {
  Eigen::VectorXd lo, hi;
  enlarged_box(demos, factor, lo, hi);
  const int d = demos.dim;
  for (int p = 0; p < (d == 1 ? per_side : per_side * per_side); ++p) {
    Eigen::VectorXd x(d);
    x[0] = lo[0] + (hi[0] - lo[0]) * (p % per_side) / (per_side - 1);
    if (d == 2) x[1] = lo[1] + (hi[1] - lo[1]) * (p / per_side) / (per_side - 1);
    starts.push_back(x);
  }
}

void add_random_starts(const PreprocessedDemos& demos, double factor, int count, std::uint64_t seed,
                       std::vector<Eigen::VectorXd>& starts) {
  Eigen::VectorXd lo, hi;
  enlarged_box(demos, factor, lo, hi);
  Random rng(seed);
  for (int p = 0; p < count; ++p) {
    Eigen::VectorXd x(demos.dim);
    for (int j = 0; j < demos.dim; ++j) x[j] = rng.uniform(lo[j], hi[j]);
    starts.push_back(x);
  }
}

}  // namespace

std::vector<Eigen::VectorXd> convergence_starts(const PreprocessedDemos& demos,
                                                const TrainParameters& params, std::uint64_t seed) {
  std::vector<Eigen::VectorXd> starts = demos.starts;
  const bool planar = demos.dim <= 2;
  if (planar) {
    add_grid_starts(demos, 1.5, params.convergence_grid, starts);
  } else {
    add_random_starts(demos, 1.5, params.convergence_random, seed, starts);
  }
  if (params.smooth_field) {  // the field is defined everywhere, and so is its certificate
    if (planar) {
      add_grid_starts(demos, 3.0, params.convergence_grid, starts);
    } else {
      add_random_starts(demos, 3.0, params.convergence_random, seed + 1, starts);
    }
    add_random_starts(demos, 10.0, params.convergence_random, seed + 2, starts);
  }
  return starts;
}

std::vector<Eigen::VectorXd> domain_starts(const Mixture& model, const Eigen::MatrixXd& points,
                                           int count) {
  std::vector<Eigen::VectorXd> inside;
  const model::PackedView view = model.view();
  for (Eigen::Index p = 0; p < points.cols(); ++p) {
    const auto ev = evaluate_centred(view, points.col(p).data());
    if (ev.in_domain) inside.push_back(points.col(p));
  }
  std::vector<Eigen::VectorXd> picked;
  if (inside.empty()) return picked;
  const size_t n = std::min(inside.size(), static_cast<size_t>(count));
  for (size_t i = 0; i < n; ++i) picked.push_back(inside[i * inside.size() / n]);
  return picked;
}

namespace {

struct Trajectory {
  bool reached = false;
  long steps = 0;
  long domain_switches = 0;
  Eigen::VectorXd end;
};

// Explicit Euler from `start` until the ball. A step that leaves the state unchanged (an
// equilibrium the iteration reached exactly) repeats forever: the trajectory fails there.
template <typename View>
Trajectory integrate_in(const View& view, const Eigen::VectorXd& start,
                        const IntegrationSettings& settings) {
  const long max_steps = static_cast<long>(std::ceil(settings.max_time_s / settings.dt_s));
  const double radius2 = settings.radius * settings.radius;
  Trajectory t;
  StateVector<double, View::Dim> x = start, previous = start;
  bool inside = true;
  bool first = true;
  for (; t.steps <= max_steps; ++t.steps) {
    if (x.squaredNorm() < radius2) {
      t.reached = true;
      break;
    }
    const auto ev = evaluate_centred(view, x.data());
    if (ev.status != Status::kOk) break;
    if (!first && ev.in_domain != inside) ++t.domain_switches;
    inside = ev.in_domain;
    first = false;
    previous = x;
    x += settings.dt_s * ev.velocity;
    if (x == previous) break;
  }
  t.end = x;
  return t;
}

Trajectory integrate(const model::PackedView& view, const Eigen::VectorXd& start,
                     const IntegrationSettings& settings) {
  return model::with_static_dim(view,
                                [&](const auto& v) { return integrate_in(v, start, settings); });
}

// Lowers `value` to `candidate` if that is smaller.
void lower_to(std::atomic<size_t>& value, size_t candidate) {
  size_t now = value.load();
  while (candidate < now && !value.compare_exchange_weak(now, candidate)) {
  }
}

// The trajectories are independent: worker threads take the starts in order. With
// stop_at_failure, no start after the first failing one found so far is integrated; every start
// before the first failure is, so the result does not depend on the threads.
std::vector<Trajectory> integrate_all(const model::PackedView& view,
                                      const std::vector<Eigen::VectorXd>& starts,
                                      const IntegrationSettings& settings, bool stop_at_failure,
                                      size_t& first_failure) {
  std::vector<Trajectory> runs(starts.size());
  std::atomic<size_t> next{0}, failure{starts.size()};
  const auto work = [&] {
    for (size_t i = next++; i < starts.size(); i = next++) {
      if (stop_at_failure && i > failure.load()) return;
      runs[i] = integrate(view, starts[i], settings);
      if (!runs[i].reached) lower_to(failure, i);
    }
  };
  // A trajectory takes thousands of steps, far more than starting a thread costs.
  const size_t wanted = settings.threads > 0 ? static_cast<size_t>(settings.threads)
                                             : std::max(1u, std::thread::hardware_concurrency());
  const size_t threads = std::min(wanted, starts.size());
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  first_failure = failure.load();
  return runs;
}

}  // namespace

ConvergenceResult simulate(const Mixture& model, const std::vector<Eigen::VectorXd>& starts,
                           const IntegrationSettings& settings, bool stop_at_failure) {
  ConvergenceResult result;
  result.starts = static_cast<int>(starts.size());
  result.dt_s = settings.dt_s;
  size_t first_failure = 0;
  const std::vector<Trajectory> runs =
      integrate_all(model.view(), starts, settings, stop_at_failure, first_failure);
  for (size_t i = 0; i < runs.size(); ++i) {
    if (stop_at_failure && i > first_failure) break;
    const Trajectory& t = runs[i];
    result.domain_switches += t.domain_switches;
    if (t.reached) {
      ++result.converged;
      result.slowest_s = std::max(result.slowest_s, static_cast<double>(t.steps) * settings.dt_s);
    } else {
      result.failed.push_back(starts[i]);
      result.failed_ends.push_back(t.end);
    }
  }
  return result;
}

}  // namespace bmds::trainer
