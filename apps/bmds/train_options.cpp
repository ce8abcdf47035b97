#include "train_options.hpp"

#include <string>

#include "bmds/model/input_error.hpp"

namespace bmds::app {

void add_train_options(CLI::App& cmd, TrainOptions& options) {
  trainer::TrainParameters& p = options.params;
  cmd.add_option("--samples,-T", p.num_samples, "T: aligned samples per demonstration")
      ->capture_default_str();
  cmd.add_option("--restarts,-R", p.restarts, "Random merge orders tried; the fewest Gaussians win")
      ->capture_default_str();
  cmd.add_option("--seed", p.seed, "Seed of the merge order and the check set")
      ->capture_default_str();
  options.e_max_given = cmd.add_option(
      "--e-max", options.e_max, "Absolute accuracy bound (default max(0.2, 1.15 x initial e_bar))");
  auto* retry =
      cmd.add_flag("--retry-changed", options.retry_changed,
                   "Retry a rejected pair once a neighbour of it has merged (default in d <= 2)");
  cmd.add_flag("--no-retry-changed", options.never_retry,
               "Never retry a rejected pair (default in d > 2)")
      ->excludes(retry);
  options.b_core_given =
      cmd.add_option("--b-core", options.b_core,
                     "(b) is required where p >= this x min p over the training points; --alpha's "
                     "value: everywhere in D (default 1 in d <= 2, alpha in d > 2)");
  cmd.add_flag("--literal-error", p.literal_error_gate,
               "Gate on the literal Eq. 3 form (sqrt of the mean)");
  cmd.add_option("--alpha", p.alpha, "Domain D: delta = alpha x min p over training points")
      ->capture_default_str();
  cmd.add_option("--rho-x", p.rho_x, "Sxx regularization (x L) when N > d")->capture_default_str();
  cmd.add_option("--rho-x-few", p.rho_x_few, "Sxx regularization (x L) when N <= d")
      ->capture_default_str();
  cmd.add_option("--rho-v", p.rho_v, "Svv regularization (x v_max)")->capture_default_str();
  cmd.add_option("--r", p.r, "Weight of the direction term of Eq. 3")->capture_default_str();
  cmd.add_option("--q", p.q, "Weight of the magnitude term of Eq. 3")->capture_default_str();
  cmd.add_option("--eps", p.eps, "eps of Eq. 3")->capture_default_str();
  cmd.add_option("--start-speed", p.start_speed_fraction,
                 "Drop leading samples slower than this x peak speed")
      ->capture_default_str();
  cmd.add_option("--grid", p.grid_per_side, "Check mesh per side (d <= 2)")->capture_default_str();
  cmd.add_option("--check-points", p.check_points, "Check set size (d > 2)")->capture_default_str();
  cmd.add_option("--validation-points", p.validation_points,
                 "Fresh points for the final validation")
      ->capture_default_str();
  cmd.add_option("--validation-rounds", p.validation_rounds,
                 "Times a certificate the validation refutes is repaired: its new (b) failures "
                 "join the checks and training runs again (0: written as is)")
      ->capture_default_str();
  options.dt_given =
      cmd.add_option("--dt", options.dt, "Sample period [s] for CSV files without a t column");
  cmd.add_option("--end-tolerance", options.load.end_tolerance_rel,
                 "Demo end points may differ by this x box diagonal")
      ->capture_default_str();
  cmd.add_option("--demos", options.demos,
                 "Use only these demos (1-based, over all inputs), e.g. --demos 1,2,3")
      ->delimiter(',');
  cmd.add_option("--pattern-similarity", p.pattern_similarity,
                 "Demos whose velocity directions agree less than this (mean cosine) are "
                 "different patterns: one chain of Gaussians each, all from G^1 (-1: one chain, "
                 "as in the paper)")
      ->capture_default_str();
  cmd.add_flag("--no-repair", options.no_repair,
               "Refuse an initial model that fails a stability condition, as in the paper "
               "(default: raise the regularization of the Gaussians involved, step by step)");
  cmd.add_flag("--paper-field", options.paper_field,
               "The paper's field (Eq. 10: hard subregions, A^1 xi outside D) instead of the "
               "continuous, speed-capped one (pair and plane blends, a band below D's edge)");
  cmd.add_option("--plane-softness", p.plane_softness,
                 "Smooth field: each plane's blend rises from the plane over 2 x this many stds "
                 "along its normal (downstream only)")
      ->capture_default_str();
  cmd.add_option("--speed-cap", p.speed_cap,
                 "Smooth field: |f| <= this x the demos' peak speed (0: no cap)")
      ->capture_default_str();
  options.band_width_given =
      cmd.add_option("--band-width", options.band_width,
                     "Smooth field: fixed width of the band below D's edge, in log p (default: "
                     "chosen among --band-widths by leave-one-demo-out error and the certificate)");
  auto* lyapunov =
      cmd.add_flag("--lyapunov", options.lyapunov,
                   "Smooth field: make f descend a quadratic Lyapunov function learned from the "
                   "demos, everywhere (no trajectory can stop or cycle; f changes where the "
                   "demos climb it; default in d > 2)");
  cmd.add_flag("--no-lyapunov", options.no_lyapunov,
               "Smooth field: no Lyapunov function (default in d <= 2)")
      ->excludes(lyapunov);
  cmd.add_option("--descent-rate", p.descent_rate,
                 "With --lyapunov: the least speed along -grad V, x the demos' peak speed")
      ->capture_default_str();
  cmd.add_option("--descent-radius", p.descent_radius,
                 "With --lyapunov: the least speed ramps down to 0 within sqrt(V) < this x the "
                 "box diagonal")
      ->capture_default_str();
  cmd.add_option("--band-widths", p.band_widths, "Smooth field: candidate band widths")
      ->delimiter(',')
      ->capture_default_str();
  cmd.add_flag("-q,--quiet", options.quiet, "No progress lines on stderr");
}

void resolve_train_options(TrainOptions& options) {
  if (options.dt_given->count() > 0) options.load.dt = options.dt;
  options.params.repair = !options.no_repair;
  if (options.e_max_given->count() > 0) options.params.e_max = options.e_max;
  if (options.b_core_given->count() > 0) options.params.b_core = options.b_core;
  if (options.retry_changed || options.never_retry)
    options.params.context_keys = options.retry_changed;
  options.params.smooth_field = !options.paper_field;
  if (options.lyapunov || options.no_lyapunov) options.params.lyapunov = options.lyapunov;
  if (options.band_width_given->count() > 0) {
    options.params.band_width = options.band_width;
    options.params.band_widths.clear();
  }
  trainer::check_parameters(options.params);
  trainer::check_load_options(options.load);
}

trainer::Demonstrations select_demos(trainer::Demonstrations all, const std::vector<int>& picks) {
  if (picks.empty()) return all;
  if (picks.size() > all.size()) {
    throw model::InputError("--demos", 0, "",
                            std::to_string(picks.size()) + " picks, more than the " +
                                std::to_string(all.size()) + " demonstrations the inputs hold");
  }
  trainer::Demonstrations out;
  for (int pick : picks) {
    if (pick < 1 || pick > static_cast<int>(all.size())) {
      throw model::InputError("--demos", 0, "",
                              "demo " + std::to_string(pick) + " does not exist (the inputs hold " +
                                  std::to_string(all.size()) + " demonstrations)");
    }
    out.push_back(all[static_cast<size_t>(pick - 1)]);
  }
  return out;
}

}  // namespace bmds::app
