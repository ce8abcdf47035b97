// Algorithm 1 (Binary Merging): the initial model, R restarts of random merging that keeps
// Theorem 1's conditions and the accuracy bound, the best restart, its validation and report.
#include "bmds/trainer/train.hpp"

#include <chrono>
#include <sstream>

#include "bmds/model/field_digest.hpp"
#include "bmds/trainer/band_selection.hpp"
#include "bmds/trainer/check_set.hpp"
#include "bmds/trainer/initial_model.hpp"
#include "bmds/trainer/patterns.hpp"
#include "bmds/trainer/restart.hpp"
#include "bmds/trainer/training_report.hpp"
#include "bmds/trainer/validation.hpp"

namespace bmds::trainer {
namespace {

constexpr std::uint64_t kStartsSeed = 7;  ///< offset of the final convergence check's starts

// The defaults that depend on the dimension, and the checks of the parameters' ranges.
TrainParameters resolve_parameters(const Demonstrations& demos, const TrainParameters& given) {
  TrainParameters params = given;
  // Measured on LASA (2-D); in d > 2 the paper's letter (docs/interpretation.md).
  const bool planar = demos.empty() || demos.front().pos.rows() <= 2;
  if (!params.b_core) params.b_core = planar ? 1.0 : params.alpha;
  if (!params.context_keys) params.context_keys = planar;
  if (!params.lyapunov) params.lyapunov = params.smooth_field && !planar;
  check_parameters(params);
  return params;
}

// One chain of Gaussians per pattern group of the demos (a tree when there are several).
ChainLayout pattern_layout(const AlignedDemos& aligned, const TrainParameters& params,
                           std::vector<std::vector<int>>& patterns, const ProgressFn& progress) {
  const auto groups = pattern_groups(direction_similarity(aligned), params.pattern_similarity);
  patterns.clear();
  for (const auto& g : groups) {
    patterns.emplace_back();
    for (int demo : g) patterns.back().push_back(demo + 1);
  }
  if (groups.size() > 1 && progress) {
    std::ostringstream os;
    os << groups.size() << " patterns (mean velocity cosine below " << params.pattern_similarity
       << " between them): " << describe_groups(patterns) << "; one chain of Gaussians each, "
       << "from G^1";
    progress(os.str());
  }
  return ChainLayout{aligned.num_samples, groups};
}

// The check set, drawn once from the initial model (the initial model must pass it), and the
// acceptance set, fresh samples drawn once with a new seed.
TrainingChecks make_checks(MixtureBuilder& builder, InitialModel& initial,
                           const PreprocessedDemos& pre, const AlignedDemos& aligned,
                           const TrainParameters& params, RepairReport& repair,
                           std::vector<std::string>& warnings, const ProgressFn& progress) {
  StabilityChecker check =
      checked_initial_model(builder, pre, aligned, params, initial, repair, warnings, progress);
  TrainingChecks checks{
      std::move(check),
      initial.mesh,
      StabilityChecker(make_check_set(initial.model, pre, aligned, params, params.seed + 1000003,
                                      params.validation_points, true),
                       params, pre.diag, pre.v_max),
      0,
      convergence_starts(pre, params, kStartsSeed + params.seed),
      {}};
  checks.acceptance_budget = checks.acceptance.check_core(initial.model, {}, false).b.failed;
  return checks;
}

// The fewest Gaussians, then the lowest error, among restarts whose trajectories converge.
const RestartOutcome& best_restart(const std::vector<RestartOutcome>& outcomes,
                                   const TrainParameters& params) {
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
  return *best;
}

CheckCounts counts_of(const StabilityResult& r) {
  return {r.b, r.c, r.c_other_side, r.d2, r.edge_points};
}

RestartReport restart_report(const RestartOutcome& o) {
  return {o.model.size(), o.error.mean_sqrt, o.error.literal, o.merges};
}

// R restarts with different merge orders; merges undone at their end are reported.
std::vector<RestartOutcome> run_restarts(Restart& restarts, int count,
                                         std::vector<std::string>& warnings) {
  std::vector<RestartOutcome> outcomes;
  for (int restart = 0; restart < count; ++restart) {
    outcomes.push_back(restarts.run(restart));
    const int undone = outcomes.back().merges.backtracked;
    if (undone > 0) {
      warnings.push_back("restart " + std::to_string(restart + 1) +
                         ": the final convergence or acceptance check failed; " +
                         std::to_string(undone) + " merges were undone");
    }
  }
  return outcomes;
}

// Everything but the validation and the warnings.
void fill_report(const PreprocessedDemos& pre, const InitialModel& initial,
                 const TrainingChecks& checks, const std::vector<RestartOutcome>& outcomes,
                 const RestartOutcome& best, const Mixture& final_model, const ConvergenceResult& c,
                 TrainingReport& report) {
  report.e_max = initial.e_max;
  const CheckSet& set = checks.check.check_set();
  report.check_set = {set.kind, set.points.cols() - set.added, set.added, set.seed,
                      checks.check.added_plane_points()};
  report.K = final_model.size();
  report.K_initial = initial.model.size();
  report.e_bar = best.error.mean_sqrt;
  report.e_bar_literal = best.error.literal;
  report.e_bar_initial = initial.error.mean_sqrt;
  report.e_bar_literal_initial = initial.error.literal;
  report.merges = best.merges;
  for (const RestartOutcome& o : outcomes) report.restarts.push_back(restart_report(o));
  report.a1_spectral_radius_initial = initial.a1_radius;
  report.a1_spectral_radius = spectral_radius(final_model.gaussians.front().A);
  report.initial_checks = counts_of(initial.checks);
  const IntegrationSettings settings = integration_settings(final_model, pre, report.parameters);
  report.convergence = {c.starts, c.converged,     c.slowest_s,
                        c.dt_s,   settings.radius, c.domain_switches};
  report.dropped_leading = pre.dropped_leading;
  report.dropped_stationary = pre.dropped_stationary;
  report.box_min = pre.box_min + pre.target;
  report.box_max = pre.box_max + pre.target;
}

// One training from the initial model: R restarts, the best one, its band (smooth field) and
// its validation on the round's fresh points.
struct Round {
  std::vector<RestartOutcome> outcomes;
  std::size_t best = 0;  ///< index into outcomes
  Mixture model;
  BandReport band;
  ConvergenceResult convergence;  ///< of `model` as shipped (its band width)
  ValidationReport validation;
  CertificateReport certificate;
  double a1_max_sym_eigenvalue = 0;
  Eigen::MatrixXd b_new_points;  ///< where the validation finds (b) newly violated
  std::vector<std::string> warnings;
};

Round train_round(MixtureBuilder& builder, TrainingChecks& checks, const InitialModel& initial,
                  const PreprocessedDemos& pre, const AlignedDemos& aligned,
                  const TrainParameters& params, int round, const ProgressFn& progress) {
  Round r;
  Restart restarts(builder, checks, initial, pre, params, progress);
  r.outcomes = run_restarts(restarts, params.restarts, r.warnings);
  const RestartOutcome& best = best_restart(r.outcomes, params);
  r.best = static_cast<std::size_t>(&best - r.outcomes.data());
  r.model = best.model;
  r.convergence = best.convergence;
  if (r.model.packed.field.smooth && !params.band_widths.empty()) {
    r.band = select_band(r.model, builder, pre, aligned, params, checks.check, checks.starts,
                         r.convergence);
    if (progress) progress("band width " + std::to_string(r.band.width));
  }
  r.validation = validate(r.model, initial.model, pre, aligned, params, round, r.warnings,
                          r.a1_max_sym_eigenvalue, r.b_new_points);
  r.certificate = certify(r.validation, r.convergence);
  return r;
}

// The smooth field's band width for the merges (band_selection.hpp), set on the builder and on
// the initial model before its checks.
void choose_merging_band(MixtureBuilder& builder, InitialModel& initial,
                         const PreprocessedDemos& pre, const TrainParameters& params,
                         const ProgressFn& progress) {
  if (!initial.model.packed.field.smooth || params.band_widths.empty()) return;
  const double w = merging_band_width(initial.model, pre, params,
                                      convergence_starts(pre, params, kStartsSeed + params.seed));
  builder.set_band_width(w);
  initial.model.packed.field.band_width = w;
  if (progress) progress("merging with band width " + std::to_string(w));
}

// A certificate that the validation refutes is repaired, not shipped: the fresh points where the
// final model newly violates (b) join the check and acceptance sets, and training runs again,
// validated on other fresh points, up to validation_rounds times.
Round train_until_certified(MixtureBuilder& builder, TrainingChecks& checks,
                            const InitialModel& initial, const PreprocessedDemos& pre,
                            const AlignedDemos& aligned, const TrainParameters& params,
                            std::vector<std::string>& warnings, const ProgressFn& progress) {
  for (int round = 0;; ++round) {
    Round r = train_round(builder, checks, initial, pre, aligned, params, round, progress);
    const long missed = static_cast<long>(r.b_new_points.cols());
    if (r.certificate.holds || missed == 0 || round == params.validation_rounds) return r;
    warnings.push_back("validation round " + std::to_string(round + 1) + ": (b) fails at " +
                       std::to_string(missed) +
                       " fresh points where the initial model holds; they join the check sets "
                       "and training runs again");
    if (progress) progress(warnings.back());
    checks.add_check_points(r.b_new_points, initial.model);
    checks.acceptance.add_points(r.b_new_points);
    checks.acceptance_budget = checks.acceptance.check_core(initial.model, {}, false).b.failed;
  }
}

model::ModelFile model_file(const PreprocessedDemos& pre, const Mixture& final_model,
                            const TrainingReport& report) {
  model::ModelFile file;
  file.dim = pre.dim;
  file.target = pre.target;
  file.alpha = report.parameters.alpha;
  file.delta = final_model.delta;
  file.gaussians = final_model.gaussians;
  file.parents = final_model.parents;
  file.field = final_model.packed.field;
  record_training(report, file);
  // Where (b) was required: D's core, p >= b_core x min p = (b_core / alpha) x delta.
  file.report["certificate"]["b_core_ratio"] =
      report.parameters.b_core.value_or(file.alpha) / file.alpha;
  // Binds the certificate to these numbers: an edited model is no longer certified.
  file.report["certificate"]["field_sha256"] = model::field_digest(file);
  return file;
}

}  // namespace

TrainingResult train(const Demonstrations& demos, const TrainParameters& given,
                     const ProgressFn& progress) {
  const auto clock_start = std::chrono::steady_clock::now();
  TrainingResult out;
  TrainingReport& report = out.report;
  report.parameters = resolve_parameters(demos, given);
  const TrainParameters& params = report.parameters;
  const PreprocessedDemos pre = preprocess(demos, params);
  const AlignedDemos aligned = align(pre, params.num_samples);
  const ChainLayout layout = pattern_layout(aligned, params, report.patterns, progress);
  out.warnings = pre.warnings;

  MixtureBuilder builder(pre, aligned, params, &layout);
  InitialModel initial = build_initial_model(builder, params, progress);
  choose_merging_band(builder, initial, pre, params, progress);
  TrainingChecks checks =
      make_checks(builder, initial, pre, aligned, params, report.repair, out.warnings, progress);
  Round round =
      train_until_certified(builder, checks, initial, pre, aligned, params, out.warnings, progress);
  out.warnings.insert(out.warnings.end(), round.warnings.begin(), round.warnings.end());
  report.band = round.band;
  report.validation = round.validation;
  report.a1_max_sym_eigenvalue = round.a1_max_sym_eigenvalue;
  fill_report(pre, initial, checks, round.outcomes, round.outcomes[round.best], round.model,
              round.convergence, report);
  report.certificate = round.certificate;
  report.demos = static_cast<int>(demos.size());
  report.warnings = out.warnings;
  out.model = model_file(pre, round.model, report);
  out.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return out;
}

}  // namespace bmds::trainer
