// The ranges of the training parameters. They keep the arithmetic finite and bound the work
// and memory of the checks (measured: 50,000 validation points take ~70 MB, 10^6 ~770 MB).
#include <cmath>
#include <cstdio>
#include <string>

#include "bmds/model/input_error.hpp"
#include "bmds/trainer/parameters.hpp"

namespace bmds::trainer {
namespace {

std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

[[noreturn]] void refuse(const char* option, const std::string& range, double value) {
  throw model::InputError("options", 0, option,
                          "must lie in " + range + ", found " + number_text(value));
}

// lo <= value <= hi (lo < value when lo_open), and finite.
void real(const char* option, double value, double lo, double hi, bool lo_open = false) {
  const bool above = lo_open ? value > lo : value >= lo;
  if (!(std::isfinite(value) && above && value <= hi)) {
    refuse(option, (lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) + "]", value);
  }
}

void whole(const char* option, long value, long lo, long hi) {
  if (value < lo || value > hi) {
    refuse(option, "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
           static_cast<double>(value));
  }
}

}  // namespace

void check_parameters(const TrainParameters& p) {
  whole("--samples", p.num_samples, 5, 500);
  real("--start-speed", p.start_speed_fraction, 0.0, 0.99);
  real("end_fraction", p.end_fraction, 0.0, 0.5, true);
  real("start_fraction", p.start_fraction, 0.0, 0.5, true);
  real("--pattern-similarity", p.pattern_similarity, -1.0, 1.0);
  real("--rho-x", p.rho_x, 0.0, 1.0);
  real("--rho-x-few", p.rho_x_few, 0.0, 1.0);
  real("--rho-v", p.rho_v, 0.0, 1.0);
  real("ridge", p.ridge, 0.0, 1.0);
  real("a1_clip", p.a1_clip, 0.0, 0.99);
  real("--r", p.r, 0.0, 1000.0);
  real("--q", p.q, 0.0, 1000.0);
  if (!(p.r + p.q > 0.0)) refuse("--r", "(0, 2000] together with --q", p.r + p.q);
  real("--eps", p.eps, 0.0, 1.0, true);
  if (p.e_max) real("--e-max", *p.e_max, 0.0, 1e6, true);
  real("--alpha", p.alpha, 0.0, 1.0, true);
  if (p.b_core) real("--b-core", *p.b_core, p.alpha, 1.0);
  whole("--grid", p.grid_per_side, 10, 400);
  whole("--check-points", p.check_points, 100, 200000);
  whole("plane_points", p.plane_points, 1, 100000);
  whole("edge_points", p.edge_points, 1, 100000);
  whole("--validation-points", p.validation_points, 100, 200000);
  whole("--validation-rounds", p.validation_rounds, 0, 10);
  real("converge_radius", p.converge_radius, 0.0, 1.0, true);
  real("convergence_time", p.convergence_time, 1.0, 1000.0);
  whole("convergence_grid", p.convergence_grid, 2, 256);
  whole("convergence_random", p.convergence_random, 1, 100000);
  whole("d1_starts", p.d1_starts, 0, 100000);
  whole("--restarts", p.restarts, 1, 100);
  whole("repair_rounds", p.repair_rounds, 0, 50);
  real("repair_factor", p.repair_factor, 1.0, 10.0);
  real("--plane-softness", p.plane_softness, 0.0, 10.0);
  real("--speed-cap", p.speed_cap, 0.0, 1000.0);
  real("--band-width", p.band_width, 0.0, 100.0);
  real("--descent-rate", p.descent_rate, 0.0, 10.0, true);
  real("--descent-radius", p.descent_radius, 0.0, 10.0, true);
  if (p.lyapunov.value_or(false) && !p.smooth_field)
    throw model::InputError("options", 0, "--lyapunov",
                            "needs the smooth field (not --paper-field)");
  if (p.band_widths.size() > 16)
    refuse("--band-widths", "0..16 candidates", static_cast<double>(p.band_widths.size()));
  for (const double w : p.band_widths) real("--band-widths", w, 0.0, 100.0);
}

}  // namespace bmds::trainer
