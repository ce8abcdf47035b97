#include "bmds/trainer/initial_model.hpp"

#include <algorithm>
#include <sstream>

#include "bmds/trainer/check_set.hpp"
#include "bmds/trainer/convergence.hpp"
#include "bmds/trainer/repair.hpp"

namespace bmds::trainer {
namespace {

void say(const ProgressFn& progress, const std::string& line) {
  if (progress) progress(line);
}

std::string core_failure(const StabilityResult& r) {
  std::ostringstream os;
  os << "the initial model fails the stability conditions (" << r.b.failed << " of " << r.b.checked
     << " check points fail (b), " << r.c.failed << " of " << r.c.checked
     << " plane points fail (c), (a) " << (r.a_holds ? "holds" : "fails") << ", (e) "
     << (r.e_holds ? "holds" : "fails") << "); first: " << r.first_failure
     << ". Check that the demonstrations reach one target; if some follow another pattern, a "
        "higher --pattern-similarity gives them a chain of their own; or try another --samples";
  return os.str();
}

std::string d1_failure(const ConvergenceResult& d1) {
  std::ostringstream os;
  os << "the initial model fails (d1): " << d1.starts - d1.converged << " of " << d1.starts
     << " trajectories from points of D do not reach the target";
  return os.str();
}

// The checks of the initial model on `checker`'s set; the failure that refuses it (empty when
// it passes). (d1) is integrated only when the other checks pass.
std::string check_initial_model(InitialModel& initial, StabilityChecker& checker,
                                const PreprocessedDemos& demos, const TrainParameters& params,
                                ConvergenceResult& d1) {
  StabilityResult& r = initial.checks;
  r = checker.check_core(initial.model, {}, false, 0, nullptr, nullptr, &initial.mesh);
  initial.edge = checker.edge_seeds(initial.model, params.edge_points);
  checker.check_edge_or_band(initial.model, initial.edge, 30,
                             integration_settings(initial.model, demos, params), r);
  // DEVIATION (docs/interpretation.md): a few check points where the initial model already
  // violates (b) (at most 1%, at the periphery of D) are reported and may not grow in number.
  if (!r.core_passed(r.b.checked / 100)) return core_failure(r);
  d1 = simulate(initial.model,
                domain_starts(initial.model, checker.check_set().points, params.d1_starts),
                integration_settings(initial.model, demos, params));
  return d1.all() ? std::string() : d1_failure(d1);
}

std::string gaussian_list(const std::vector<int>& gaussians) {
  std::ostringstream os;
  for (size_t i = 0; i < gaussians.size(); ++i) os << (i ? ", " : "") << "G^" << gaussians[i] + 1;
  return os.str();
}

// The Gaussians whose regularization the repair raised, with their final scales.
std::vector<RepairedGaussian> repaired(const MixtureBuilder& builder) {
  std::vector<RepairedGaussian> out;
  for (const auto& [range, scale] : builder.raised()) {
    out.push_back({range.first + 1, range.second + 1, scale});
  }
  return out;
}

std::string repair_summary(const RepairReport& repair) {
  std::ostringstream os;
  os << repair.rounds << " round(s) raised the Sxx regularization of the Gaussians on samples ";
  double largest = 1.0;
  for (size_t i = 0; i < repair.gaussians.size(); ++i) {
    const RepairedGaussian& g = repair.gaussians[i];
    os << (i ? ", " : "") << g.first_sample;
    if (g.last_sample != g.first_sample) os << "-" << g.last_sample;
    largest = std::max(largest, g.rho_x_scale);
  }
  os << " (up to " << largest << " x rho_x)";
  return os.str();
}

// What the initial model failed before the repair.
std::string as_built(const RepairReport& repair) {
  std::ostringstream os;
  os << repair.b.failed << " of " << repair.b.checked << " check points failed (b), "
     << repair.c.failed << " of " << repair.c.checked << " plane points (c), " << repair.d1_failed
     << " (d1) trajectories did not converge";
  return os.str();
}

void note_tolerated(const StabilityResult& r, const RepairReport& repair,
                    std::vector<std::string>& warnings) {
  if (repair.rounds > 0) {
    warnings.push_back("the initial model as built failed the stability conditions (" +
                       as_built(repair) + "); repaired: " + repair_summary(repair));
  }
  if (r.b.failed > 0) {
    std::ostringstream os;
    os << "the initial model violates (b) at " << r.b.failed << " of " << r.b.checked
       << " check points (worst relative value " << r.b_worst << "); merges may not add to them";
    warnings.push_back(os.str());
  }
}

void record_as_built(const StabilityResult& checks, const std::string& failure,
                     const ConvergenceResult& d1, RepairReport& repair) {
  repair.failure = failure;
  repair.b = checks.b;
  repair.c = checks.c;
  repair.d1_failed = d1.starts - d1.converged;
}

void raise(MixtureBuilder& builder, const Mixture& model, const std::vector<int>& gaussians,
           double factor) {
  std::vector<SampleRange> ranges;
  for (int k : gaussians) {
    const model::GaussianRecord& g = model.gaussians[static_cast<size_t>(k)];
    ranges.emplace_back(g.first_sample - 1, g.last_sample - 1);
  }
  builder.raise_regularization(ranges, factor);
}

}  // namespace

InitialModel build_initial_model(MixtureBuilder& builder, const TrainParameters& params,
                                 const ProgressFn& progress) {
  InitialModel initial;
  initial.model = builder.build(builder.initial_ranges());
  initial.a1_radius = builder.a1_radius();
  // The error is cheaper than the checks: first.
  initial.error = builder.error(initial.model);
  const double e = initial.error.gated(params);
  initial.e_max = params.e_max ? *params.e_max : std::max(0.2, 1.15 * e);
  std::ostringstream os;
  os << "initial model: K = " << initial.model.size() << ", e_bar = " << initial.error.mean_sqrt
     << " (literal " << initial.error.literal << "), e_max = " << std::to_string(initial.e_max);
  say(progress, os.str());
  if (e > initial.e_max) {
    std::ostringstream why;
    why << "the initial model's error e_bar = " << e << " already exceeds e_max = " << initial.e_max
        << "; raise --e-max above it (or leave it unset for the default max(0.2, 1.15 x initial))";
    throw TrainingError(why.str());
  }
  return initial;
}

StabilityChecker checked_initial_model(MixtureBuilder& builder, const PreprocessedDemos& demos,
                                       const AlignedDemos& aligned, const TrainParameters& params,
                                       InitialModel& initial, RepairReport& repair,
                                       std::vector<std::string>& warnings,
                                       const ProgressFn& progress) {
  for (int round = 0;; ++round) {
    if (round > 0) initial = build_initial_model(builder, params, progress);
    StabilityChecker checker(
        make_check_set(initial.model, demos, aligned, params, params.seed, params.check_points),
        params, demos.diag, demos.v_max);
    ConvergenceResult d1;
    const std::string failure = check_initial_model(initial, checker, demos, params, d1);
    if (round == 0) record_as_built(initial.checks, failure, d1, repair);
    if (failure.empty()) {
      repair.rounds = round;
      repair.gaussians = repaired(builder);
      note_tolerated(initial.checks, repair, warnings);
      say(progress, "initial model passes (a) (b) (c) (d1) (e); (d2) edge points failing: " +
                        std::to_string(initial.checks.d2.failed) + " of " +
                        std::to_string(initial.checks.edge_points));
      return checker;
    }
    if (!params.repair) throw TrainingError(failure);
    const std::vector<int> offenders = offending_gaussians(
        initial.model, checker, initial.mesh, initial.checks, initial.checks.b.checked / 100, d1);
    if (round == params.repair_rounds || offenders.empty()) {
      repair.rounds = round;
      repair.gaussians = repaired(builder);
      throw TrainingError(failure + ". The repair did not help: " +
                          (repair.gaussians.empty() ? std::string("no Gaussian to change was found")
                                                    : repair_summary(repair)) +
                          "; as built, " + as_built(repair));
    }
    say(progress, "repair round " + std::to_string(round + 1) + ": raising the regularization of " +
                      gaussian_list(offenders));
    raise(builder, initial.model, offenders, params.repair_factor);
  }
}

}  // namespace bmds::trainer
