// Algorithm 1 (Binary Merging): initial GMM with one Gaussian per aligned index, random merging
// of adjacent Gaussians that keeps Theorem 1's conditions and the accuracy bound, restarts.
#include "bmds/trainer/train.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <sstream>

#include "bmds/runtime/evaluate.hpp"
#include "bmds/trainer/accuracy.hpp"
#include "bmds/trainer/check_set.hpp"
#include "bmds/trainer/convergence.hpp"
#include "bmds/trainer/gaussian_fit.hpp"
#include "bmds/trainer/mixture.hpp"
#include "bmds/trainer/patterns.hpp"
#include "bmds/trainer/random.hpp"
#include "bmds/trainer/stability.hpp"
#include "bmds/trainer/training_data.hpp"

namespace bmds::trainer {
namespace {

using nlohmann::json;
using Range = std::pair<int, int>;  // 0-based aligned indices, inclusive

struct Rejections {
  long accuracy = 0, a = 0, b = 0, c = 0, d2 = 0, e = 0;
  json to_json() const {
    return {{"accuracy", accuracy}, {"a", a}, {"b", b}, {"c", c}, {"d2", d2}, {"e", e}};
  }
};

struct RestartOutcome {
  Mixture model;
  Accuracy error;
  long attempts = 0;
  long accepted = 0;
  int backtracked = 0;  ///< accepted merges undone because the final convergence check failed
  Rejections rejections;
  ConvergenceResult convergence;
  json to_json() const {
    return {{"K", model.size()},
            {"e_bar", error.mean_sqrt},
            {"e_bar_literal", error.literal},
            {"merge_attempts", attempts},
            {"merges_accepted", accepted},
            {"backtracked_merges", backtracked},
            {"rejections", rejections.to_json()}};
  }
};

json count_json(const ConditionCount& c) {
  return {{"checked", c.checked}, {"failed", c.failed}, {"boundary", c.boundary}};
}

json vector_json(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// Everything that stays fixed while merging.
class Trainer {
 public:
  Trainer(const PreprocessedDemos& demos, const AlignedDemos& aligned,
          const TrainParameters& params, const ProgressFn& progress)
      : demos_(demos),
        aligned_(aligned),
        params_(params),
        progress_(progress),
        fit_{aligned, params, demos.diag, demos.v_max},
        training_(training_points(aligned)) {}

  // The initial ranges: G^1 covers the last ~2% of the motion, G^K the first ~3%, one
  // Gaussian per aligned index in between.
  std::vector<Range> initial_ranges() const {
    const int t = aligned_.num_samples;
    const int n_end =
        std::max(2, 1 + static_cast<int>(std::lround(params_.end_fraction * (t - 1))));
    const int n_start =
        std::max(2, 1 + static_cast<int>(std::lround(params_.start_fraction * (t - 1))));
    std::vector<Range> ranges{{0, n_end - 1}};
    for (int i = n_end; i < t - n_start; ++i) ranges.emplace_back(i, i);
    ranges.emplace_back(t - n_start, t - 1);
    return ranges;
  }

  Mixture build(const std::vector<Range>& ranges) {
    std::vector<model::GaussianRecord> gs;
    gs.reserve(ranges.size());
    for (size_t k = 0; k < ranges.size(); ++k) gs.push_back(fit(ranges[k], k == 0));
    return finish(std::move(gs));
  }

  // Replaces Gaussians i and i+1 of `model` by one fitted on the union of their ranges.
  Mixture merge(const Mixture& model, int i) {
    std::vector<model::GaussianRecord> gs = model.gaussians;
    const Range joined{gs[static_cast<size_t>(i)].first_sample - 1,
                       gs[static_cast<size_t>(i) + 1].last_sample - 1};
    gs[static_cast<size_t>(i)] = fit(joined, i == 0);
    gs.erase(gs.begin() + i + 1);
    return finish(std::move(gs));
  }

  Accuracy error(const Mixture& m) { return accuracy(m, aligned_, training_, params_); }

  double a1_radius() const { return a1_radius_; }

  // Starts for trajectories: 2-D a grid over the demo box x 1.5, d > 2 random starts in it;
  // plus every demo's first point.
  std::vector<Eigen::VectorXd> convergence_starts(std::uint64_t seed) const {
    std::vector<Eigen::VectorXd> starts = demos_.starts;
    Eigen::VectorXd lo, hi;
    enlarged_box(demos_, 1.5, lo, hi);
    const int d = demos_.dim;
    if (d <= 2) {
      const int n = params_.convergence_grid;
      const int total = d == 1 ? n : n * n;
      for (int p = 0; p < total; ++p) {
        Eigen::VectorXd x(d);
        x[0] = lo[0] + (hi[0] - lo[0]) * (p % n) / (n - 1);
        if (d == 2) x[1] = lo[1] + (hi[1] - lo[1]) * (p / n) / (n - 1);
        starts.push_back(x);
      }
    } else {
      Random rng(seed);
      for (int p = 0; p < params_.convergence_random; ++p) {
        Eigen::VectorXd x(d);
        for (int j = 0; j < d; ++j) x[j] = rng.uniform(lo[j], hi[j]);
        starts.push_back(x);
      }
    }
    return starts;
  }

  IntegrationSettings integration(const Mixture& m) const {
    IntegrationSettings s;
    s.dt_s = stable_step(m, demos_.mean_dt);
    s.max_time_s = 20.0 * demos_.max_duration;
    s.radius = params_.converge_radius * demos_.diag;
    return s;
  }

  void say(const std::string& line) const {
    if (progress_) progress_(line);
  }

 private:
  model::GaussianRecord fit(const Range& r, bool target) {
    if (!target) return fit_gaussian(fit_, r.first, r.second);
    return fit_target_gaussian(fit_, r.first, r.second, &a1_radius_);
  }

  Mixture finish(std::vector<model::GaussianRecord> gs) {
    set_target_bias(gs.front(), gs.size() > 1 ? &gs[1] : nullptr);
    return assemble(std::move(gs), params_.alpha, training_);
  }

  const PreprocessedDemos& demos_;
  const AlignedDemos& aligned_;
  const TrainParameters& params_;
  const ProgressFn& progress_;
  FitContext fit_;
  DensityTable training_;
  double a1_radius_ = 0.0;
};

std::string describe(const Mixture& m, const Accuracy& e) {
  std::ostringstream os;
  os << "K = " << m.size() << ", e_bar = " << e.mean_sqrt << " (literal " << e.literal << ")";
  return os.str();
}

// Points of D among the check points, evenly spread, for (d1).
std::vector<Eigen::VectorXd> domain_starts(const Mixture& m, const CheckSet& set, int count) {
  std::vector<Eigen::VectorXd> inside;
  const model::PackedView view = m.view();
  for (Eigen::Index p = 0; p < set.points.cols(); ++p) {
    const auto ev = evaluate_centred(view, set.points.col(p).data());
    if (ev.in_domain) inside.push_back(set.points.col(p));
  }
  std::vector<Eigen::VectorXd> picked;
  if (inside.empty()) return picked;
  const size_t n = std::min(inside.size(), static_cast<size_t>(count));
  for (size_t i = 0; i < n; ++i) picked.push_back(inside[i * inside.size() / n]);
  return picked;
}

}  // namespace

TrainingResult train(const Demonstrations& demos, const TrainParameters& given,
                     const ProgressFn& progress) {
  const auto clock_start = std::chrono::steady_clock::now();
  TrainParameters params = given;
  // Measured on LASA (2-D); in d > 2 the paper's letter (docs/interpretation.md).
  const bool planar = demos.empty() || demos.front().pos.rows() <= 2;
  if (!params.b_core) params.b_core = planar ? 1.0 : params.alpha;
  if (!params.context_keys) params.context_keys = planar;
  check_parameters(params);
  const PreprocessedDemos pre = preprocess(demos, params);
  const AlignedDemos aligned = align(pre, params.num_samples);
  // One chain of Gaussians represents one pattern: refuse demos that follow several.
  const auto groups = pattern_groups(direction_similarity(aligned), params.pattern_similarity);
  if (groups.size() > 1) {
    std::ostringstream os;
    os << "the demonstrations follow " << groups.size()
       << " different patterns (velocity directions at the same normalized time disagree; "
          "mean cosine below "
       << params.pattern_similarity << " between groups):";
    for (const auto& g : groups) {
      os << " {";
      for (size_t i = 0; i < g.size(); ++i) os << (i ? "," : "") << g[i] + 1;
      os << "}";
    }
    os << ". Binary Merging learns one time-indexed chain of Gaussians, i.e. one pattern: train "
          "each group on its own with --demos (e.g. --demos ";
    for (size_t i = 0; i < groups.front().size(); ++i)
      os << (i ? "," : "") << groups.front()[i] + 1;
    os << ")";
    throw TrainingError(os.str());
  }
  Trainer trainer(pre, aligned, params, progress);
  TrainingResult out;
  out.warnings = pre.warnings;

  // Initial model (Eq. 13) and its error; the error is cheaper than the checks: first.
  const Mixture initial = trainer.build(trainer.initial_ranges());
  const double a1_radius_initial = trainer.a1_radius();
  const Accuracy e_initial = trainer.error(initial);
  const double e_max = params.e_max ? *params.e_max : std::max(0.2, 1.15 * e_initial.gated(params));
  trainer.say("initial model: " + describe(initial, e_initial) +
              ", e_max = " + std::to_string(e_max));
  if (e_initial.gated(params) > e_max) {
    std::ostringstream os;
    os << "the initial model's error e_bar = " << e_initial.gated(params)
       << " already exceeds e_max = " << e_max
       << "; raise --e-max above it (or leave it unset for the default max(0.2, 1.15 x initial))";
    throw TrainingError(os.str());
  }

  // The check set, drawn once from the initial model; the initial model must pass it.
  const int sampled = params.check_points;
  StabilityChecker checker(make_check_set(initial, pre, aligned, params, params.seed, sampled),
                           params, pre.diag, pre.v_max);
  MeshVerdicts initial_mesh;
  StabilityResult initial_checks =
      checker.check_core(initial, {}, false, 0, nullptr, nullptr, &initial_mesh);
  EdgeVerdicts initial_edge = checker.edge_seeds(initial, params.edge_points);
  checker.check_edge(initial, initial_edge, 30, initial_checks);
  // DEVIATION (docs/interpretation.md): a few check points where the initial model already
  // violates (b) (at most 1%, at the periphery of D) are reported and may not grow in number.
  const long b_budget_initial = initial_checks.b.checked / 100;
  if (!initial_checks.core_passed(b_budget_initial)) {
    std::ostringstream os;
    os << "the initial model fails the stability conditions (" << initial_checks.b.failed << " of "
       << initial_checks.b.checked << " check points fail (b), " << initial_checks.c.failed
       << " of " << initial_checks.c.checked << " plane points fail (c), (a) "
       << (initial_checks.a_holds ? "holds" : "fails") << ", (e) "
       << (initial_checks.e_holds ? "holds" : "fails")
       << "); first: " << initial_checks.first_failure
       << ". Check that the demonstrations follow one pattern to one target, or try another "
          "--samples";
    throw TrainingError(os.str());
  }
  if (initial_checks.b.failed > 0) {
    std::ostringstream os;
    os << "the initial model violates (b) at " << initial_checks.b.failed << " of "
       << initial_checks.b.checked << " check points (worst relative value "
       << initial_checks.b_worst << "); merges may not add to them";
    out.warnings.push_back(os.str());
  }
  const long allowed_d2 = initial_checks.d2.failed;
  {
    const auto d1 = simulate(initial, domain_starts(initial, checker.check_set(), params.d1_starts),
                             trainer.integration(initial));
    if (!d1.all()) {
      std::ostringstream os;
      os << "the initial model fails (d1): " << d1.starts - d1.converged << " of " << d1.starts
         << " trajectories from points of D do not reach the target";
      throw TrainingError(os.str());
    }
  }
  trainer.say("initial model passes (a) (b) (c) (d1) (e); (d2) edge points failing: " +
              std::to_string(allowed_d2) + " of " + std::to_string(initial_checks.edge_points));

  const std::vector<Eigen::VectorXd> starts = trainer.convergence_starts(params.seed + 7);
  // Validation on fresh samples (a new seed, drawn once): a restart's model must pass it as
  // well as the convergence check, or its last merges are undone.
  StabilityChecker acceptance(make_check_set(initial, pre, aligned, params, params.seed + 1000003,
                                             params.validation_points, true),
                              params, pre.diag, pre.v_max);
  const long validation_budget = acceptance.check_core(initial, {}, false).b.failed;
  std::vector<RestartOutcome> outcomes;
  // One state of a restart's merge sequence.
  struct Step {
    Mixture model;
    MeshVerdicts mesh;        // (b) on the check set, per point
    EdgeVerdicts edge;        // the edge of D, projected for this model, and (d2) there
    std::vector<int> merged;  // key of the pair whose merge produced this state
  };
  // The sampled checks are not a proof: a restart's model must also converge from every start
  // and pass (a), (b), (c), (e) on a second, denser check set (the acceptance set).
  auto acceptable = [&](const Mixture& m, ConvergenceResult& convergence) {
    convergence = simulate(m, starts, trainer.integration(m));
    if (!convergence.all()) return false;
    return acceptance.check_core(m, {}, true, validation_budget).core_passed(validation_budget);
  };
  // Verdicts of every check point for `m`, after the check set has grown.
  auto full_mesh = [&](const Mixture& m) {
    MeshVerdicts mesh;
    checker.check_core(m, {}, false, 0, nullptr, nullptr, &mesh);
    return mesh;
  };
  constexpr int kMaxBacktracks = 10;

  for (int restart = 0; restart < params.restarts; ++restart) {
    Random rng(Random::mix(params.seed) + static_cast<std::uint64_t>(restart));
    RestartOutcome run;
    std::vector<Step> history{Step{initial, initial_mesh, initial_edge, {}}};
    // A tried pair is identified by its two sample ranges and, when context_keys, by its
    // neighbours' too: the checks of a merge depend on the pairs it forms with them.
    std::set<std::vector<int>> tried;
    auto key = [&](const Mixture& m, int i) {
      std::vector<int> k;
      const int lo = *params.context_keys ? std::max(0, i - 1) : i;
      const int hi = *params.context_keys ? std::min(m.size() - 1, i + 2) : i + 1;
      for (int j = lo; j <= hi; ++j) {
        k.push_back(m.gaussians[static_cast<size_t>(j)].first_sample);
        k.push_back(m.gaussians[static_cast<size_t>(j)].last_sample);
      }
      return k;
    };
    for (int round = 0;; ++round) {
      for (;;) {  // Algorithm 1: random untried adjacent pairs until none is left
        const Step& now = history.back();
        const Mixture& current = now.model;
        std::vector<int> untried;
        for (int i = 0; i + 1 < current.size(); ++i) {
          if (tried.count(key(current, i)) == 0) untried.push_back(i);
        }
        if (untried.empty()) break;
        const int i = untried[rng.index(untried.size())];
        ++run.attempts;
        Step next{trainer.merge(current, i), MeshVerdicts(), EdgeVerdicts(), key(current, i)};
        const Accuracy e = trainer.error(next.model);
        bool ok = e.gated(params) <= e_max;
        if (!ok) {
          ++run.rejections.accuracy;
        } else {
          std::vector<int> planes;
          for (int k = std::max(1, i - 1); k <= std::min(next.model.size() - 1, i + 1); ++k)
            planes.push_back(k);
          const MergeScope scope{std::max(0, i - 1), std::min(next.model.size() - 1, i + 1)};
          const long budget = now.mesh.failed_count;
          StabilityResult r =
              checker.check_core(next.model, planes, true, budget, &now.mesh, &scope, &next.mesh);
          if (!r.core_passed(budget)) {
            ok = false;
            if (!r.e_holds)
              ++run.rejections.e;
            else if (!r.a_holds)
              ++run.rejections.a;
            else if (r.b.failed > budget)
              ++run.rejections.b;
            else
              ++run.rejections.c;
          } else {
            next.edge = now.edge;
            checker.check_edge(next.model, next.edge, 6, r);
            if (r.d2.failed > allowed_d2) {
              ok = false;
              ++run.rejections.d2;
            }
          }
        }
        if (!ok) {
          tried.insert(next.merged);
          continue;
        }
        ++run.accepted;
        history.push_back(std::move(next));
        if (run.accepted % 10 == 0) {
          trainer.say("restart " + std::to_string(restart + 1) + ": " +
                      std::to_string(run.accepted) + " merges, " +
                      describe(history.back().model, e));
        }
      }
      if (acceptable(history.back().model, run.convergence)) break;
      if (history.size() == 1) break;  // the initial model itself fails: nothing to undo
      // (b) violations that the acceptance set found between the check points: from now on,
      // merges are checked there too (else the same kind of merge fails again at the end).
      const Eigen::MatrixXd missed = run.convergence.all()
                                         ? acceptance.failing_points(history.back().model)
                                         : Eigen::MatrixXd(pre.dim, 0);
      // Find the last acceptable state (binary search: later states build on earlier ones),
      // undo the merges after it, forbid the one that broke it, and merge on from there.
      size_t good = 0, bad = history.size() - 1;
      while (bad - good > 1) {
        const size_t mid = (good + bad) / 2;
        ConvergenceResult ignored;
        (acceptable(history[mid].model, ignored) ? good : bad) = mid;
      }
      tried.insert(history[good + 1].merged);
      run.backtracked += static_cast<int>(history.size() - 1 - good);
      history.resize(good + 1);
      // The search assumes that a state fails when an earlier one does; if not, walk back.
      while (!acceptable(history.back().model, run.convergence) && history.size() > 1) {
        history.pop_back();
        ++run.backtracked;
      }
      if (missed.cols() > 0) {
        checker.add_points(missed);
        initial_mesh = full_mesh(initial);
      }
      history.back().mesh = full_mesh(history.back().model);
      if (round + 1 == kMaxBacktracks) break;
    }
    run.model = history.back().model;
    run.error = trainer.error(run.model);
    if (run.backtracked > 0) {
      out.warnings.push_back("restart " + std::to_string(restart + 1) +
                             ": the final convergence or acceptance check failed; " +
                             std::to_string(run.backtracked) + " merges were undone");
    }
    trainer.say("restart " + std::to_string(restart + 1) +
                " done: " + describe(run.model, run.error) + ", " + std::to_string(run.attempts) +
                " attempts, " + std::to_string(run.accepted) + " accepted, " +
                std::to_string(run.convergence.converged) + "/" +
                std::to_string(run.convergence.starts) + " starts converge");
    outcomes.push_back(std::move(run));
  }

  // Keep the fewest Gaussians, then the lowest error, among restarts whose trajectories converge.
  const RestartOutcome* best = nullptr;
  for (const RestartOutcome& o : outcomes) {
    if (!o.convergence.all()) continue;
    if (best == nullptr || o.model.size() < best->model.size() ||
        (o.model.size() == best->model.size() &&
         o.error.gated(params) < best->error.gated(params))) {
      best = &o;
    }
  }
  if (best == nullptr) {
    throw TrainingError(
        "no restart produced a model whose trajectories all converge (even the "
        "initial model fails the convergence check)");
  }
  const Mixture& final_model = best->model;

  // The reported validation: yet another fresh set, used for nothing else.
  StabilityChecker validator(make_check_set(initial, pre, aligned, params, params.seed + 2000003,
                                            params.validation_points, true),
                             params, pre.diag, pre.v_max);
  StabilityResult validation = validator.check_core(final_model, {}, false);
  EdgeVerdicts final_edge = validator.edge_seeds(final_model, params.edge_points);
  validator.check_edge(final_model, final_edge, 30, validation);
  if (validation.b.failed > 0) {
    out.warnings.push_back(
        std::to_string(validation.b.failed) + " of " + std::to_string(validation.b.checked) +
        " validation points violate (b) in the final model (worst relative "
        "value " +
        std::to_string(validation.b_worst) + "; first " + validation.first_failure + ")");
  }
  if (validation.d2.failed > 0) {
    out.warnings.push_back(std::to_string(validation.d2.failed) + " of " +
                           std::to_string(validation.edge_points) +
                           " edge points of D fail (d2) in the final model (the fallback A^1 xi "
                           "opposes a demonstration that moves away from the target there)");
  }

  // The model file.
  model::ModelFile& file = out.model;
  file.dim = pre.dim;
  file.target = pre.target;
  file.alpha = params.alpha;
  file.delta = final_model.delta;
  file.gaussians = final_model.gaussians;
  file.parameters = {
      {"T", params.num_samples},
      {"restarts", params.restarts},
      {"seed", params.seed},
      {"r", params.r},
      {"q", params.q},
      {"eps", params.eps},
      {"e_max", e_max},
      {"e_max_given", params.e_max.has_value()},
      {"error_gate", params.literal_error_gate ? "literal" : "mean_sqrt"},
      {"alpha", params.alpha},
      {"rho_x", params.rho_x},
      {"rho_x_few", params.rho_x_few},
      {"rho_v", params.rho_v},
      {"ridge", params.ridge},
      {"a1_clip", params.a1_clip},
      {"start_speed_fraction", params.start_speed_fraction},
      {"end_fraction", params.end_fraction},
      {"start_fraction", params.start_fraction},
      {"check_set", checker.check_set().kind},
      {"check_points", checker.check_set().points.cols() - checker.check_set().added},
      {"check_points_added", checker.check_set().added},
      {"check_seed", checker.check_set().seed},
      {"plane_points", params.plane_points},
      {"edge_points", params.edge_points},
      {"validation_points", params.validation_points},
      {"converge_radius", params.converge_radius},
      {"b_core", params.b_core.value_or(params.alpha)},
      {"retry_changed", *params.context_keys}};
  json restarts = json::array();
  for (const RestartOutcome& o : outcomes) restarts.push_back(o.to_json());
  const IntegrationSettings settings = trainer.integration(final_model);
  file.report = {
      {"K", final_model.size()},
      {"K_initial", initial.size()},
      {"e_bar", best->error.mean_sqrt},
      {"e_bar_literal", best->error.literal},
      {"e_bar_initial", e_initial.mean_sqrt},
      {"e_bar_literal_initial", e_initial.literal},
      {"e_max", e_max},
      {"merge_attempts", best->attempts},
      {"merges_accepted", best->accepted},
      {"rejections", best->rejections.to_json()},
      {"restarts", restarts},
      {"a1_spectral_radius_initial", a1_radius_initial},
      {"a1_spectral_radius", spectral_radius(final_model.gaussians.front().A)},
      {"a1_max_sym_eigenvalue", validation.a1_max_sym_eig},
      {"initial_checks",
       {{"b", count_json(initial_checks.b)},
        {"c", count_json(initial_checks.c)},
        {"c_other_side", count_json(initial_checks.c_other_side)},
        {"d2", count_json(initial_checks.d2)},
        {"edge_points", initial_checks.edge_points}}},
      {"validation",
       {{"points", params.validation_points},
        {"seed", params.seed + 2000003},
        {"a", validation.a_holds},
        {"e", validation.e_holds},
        {"b", count_json(validation.b)},
        {"b_rim_points", validation.b_rim_points},
        {"c", count_json(validation.c)},
        {"c_other_side", count_json(validation.c_other_side)},
        {"d2", count_json(validation.d2)},
        {"edge_points", validation.edge_points}}},
      {"convergence",
       {{"starts", best->convergence.starts},
        {"converged", best->convergence.converged},
        {"slowest_s", best->convergence.slowest_s},
        {"dt_s", settings.dt_s},
        {"radius", settings.radius},
        {"domain_switches", best->convergence.domain_switches}}},
      {"preprocessing",
       {{"dropped_leading", pre.dropped_leading}, {"dropped_stationary", pre.dropped_stationary}}},
      {"box_min", vector_json(pre.box_min + pre.target)},
      {"box_max", vector_json(pre.box_max + pre.target)},
      {"demos", static_cast<int>(demos.size())},
      {"warnings", out.warnings}};
  out.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return out;
}

}  // namespace bmds::trainer
