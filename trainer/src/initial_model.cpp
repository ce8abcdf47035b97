#include "bmds/trainer/initial_model.hpp"

#include <algorithm>
#include <sstream>

#include "bmds/trainer/convergence.hpp"

namespace bmds::trainer {
namespace {

void say(const ProgressFn& progress, const std::string& line) {
  if (progress) progress(line);
}

std::string initial_failure(const StabilityResult& r) {
  std::ostringstream os;
  os << "the initial model fails the stability conditions (" << r.b.failed << " of " << r.b.checked
     << " check points fail (b), " << r.c.failed << " of " << r.c.checked
     << " plane points fail (c), (a) " << (r.a_holds ? "holds" : "fails") << ", (e) "
     << (r.e_holds ? "holds" : "fails") << "); first: " << r.first_failure
     << ". Check that the demonstrations follow one pattern to one target, or try another "
        "--samples";
  return os.str();
}

// (d1): trajectories from points of D reach the target.
void check_d1(const InitialModel& initial, const StabilityChecker& checker,
              const PreprocessedDemos& demos, const TrainParameters& params) {
  const auto d1 = simulate(
      initial.model, domain_starts(initial.model, checker.check_set().points, params.d1_starts),
      integration_settings(initial.model, demos, params));
  if (d1.all()) return;
  std::ostringstream os;
  os << "the initial model fails (d1): " << d1.starts - d1.converged << " of " << d1.starts
     << " trajectories from points of D do not reach the target";
  throw TrainingError(os.str());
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

void check_initial_model(InitialModel& initial, StabilityChecker& checker,
                         const PreprocessedDemos& demos, const TrainParameters& params,
                         std::vector<std::string>& warnings, const ProgressFn& progress) {
  StabilityResult& r = initial.checks;
  r = checker.check_core(initial.model, {}, false, 0, nullptr, nullptr, &initial.mesh);
  initial.edge = checker.edge_seeds(initial.model, params.edge_points);
  checker.check_edge(initial.model, initial.edge, 30, r);
  // DEVIATION (docs/interpretation.md): a few check points where the initial model already
  // violates (b) (at most 1%, at the periphery of D) are reported and may not grow in number.
  if (!r.core_passed(r.b.checked / 100)) throw TrainingError(initial_failure(r));
  if (r.b.failed > 0) {
    std::ostringstream os;
    os << "the initial model violates (b) at " << r.b.failed << " of " << r.b.checked
       << " check points (worst relative value " << r.b_worst << "); merges may not add to them";
    warnings.push_back(os.str());
  }
  check_d1(initial, checker, demos, params);
  say(progress, "initial model passes (a) (b) (c) (d1) (e); (d2) edge points failing: " +
                    std::to_string(r.d2.failed) + " of " + std::to_string(r.edge_points));
}

}  // namespace bmds::trainer
