#include "bmds/trainer/band_selection.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

#include "bmds/runtime/evaluate.hpp"
#include "bmds/trainer/accuracy.hpp"

namespace bmds::trainer {
namespace {

Eigen::MatrixXd without_column(const Eigen::MatrixXd& m, Eigen::Index j) {
  Eigen::MatrixXd out(m.rows(), m.cols() - 1);
  out.leftCols(j) = m.leftCols(j);
  out.rightCols(m.cols() - 1 - j) = m.rightCols(m.cols() - 1 - j);
  return out;
}

AlignedDemos without_demo(const AlignedDemos& all, int left_out) {
  AlignedDemos out = all;
  out.num_demos = all.num_demos - 1;
  for (size_t t = 0; t < all.pos.size(); ++t) {
    out.pos[t] = without_column(all.pos[t], left_out);
    out.vel[t] = without_column(all.vel[t], left_out);
  }
  return out;
}

// The model's structure (its Gaussians' sample ranges on `layout`) fitted again on `data`.
Mixture refit(const Mixture& model, const MixtureBuilder& builder, const AlignedDemos& data,
              const ChainLayout& layout, const TrainParameters& params,
              const PreprocessedDemos& demos) {
  const FitContext ctx{data, params, demos.diag, demos.v_max};
  std::vector<model::GaussianRecord> gs;
  for (const model::GaussianRecord& g : model.gaussians) {
    const SampleRange range{g.first_sample - 1, g.last_sample - 1};
    gs.push_back(fit_range(ctx, layout, range, builder.rho_x_scale(range)));
  }
  DensityTable training(training_points(data));
  return finish_mixture(std::move(gs), layout, params.alpha, training, model.packed.field);
}

// LASA's velocity error, mean of |v - f| / sqrt(d), over the samples moving at >= min_speed.
double velocity_error(const Mixture& m, const Eigen::MatrixXd& pos, const Eigen::MatrixXd& vel,
                      double min_speed) {
  const model::PackedView view = m.view();
  double sum = 0.0;
  long count = 0;
  for (Eigen::Index t = 0; t < pos.cols(); ++t) {
    if (vel.col(t).norm() < min_speed) continue;
    const model::PackedState x = pos.col(t);
    const auto ev = evaluate_centred(view, x.data());
    const Eigen::Map<const Eigen::VectorXd> f(ev.velocity.data(), view.dim);
    sum += (vel.col(t) - f).norm();
    ++count;
  }
  return count > 0 ? sum / static_cast<double>(count) / std::sqrt(static_cast<double>(view.dim))
                   : 0.0;
}

}  // namespace

std::vector<double> lodo_errors(const Mixture& model, const MixtureBuilder& builder,
                                const PreprocessedDemos& demos, const AlignedDemos& aligned,
                                const TrainParameters& params, const std::vector<double>& widths) {
  std::vector<double> errors(widths.size(), 0.0);
  // A demo alone on its chain leaves no demo to fit that chain on: it makes no fold.
  std::vector<std::pair<int, ChainLayout>> folds;
  for (int j = 0; j < aligned.num_demos; ++j) {
    ChainLayout layout;
    if (without_demo(builder.layout(), j, layout)) folds.emplace_back(j, std::move(layout));
  }
  const double count = static_cast<double>(folds.size());
  for (const auto& [j, layout] : folds) {
    Mixture fold = refit(model, builder, without_demo(aligned, j), layout, params, demos);
    const auto& pos = demos.pos[static_cast<size_t>(j)];
    const auto& vel = demos.vel[static_cast<size_t>(j)];
    for (size_t w = 0; w < widths.size(); ++w) {
      fold.packed.field.band_width = widths[w];
      errors[w] += velocity_error(fold, pos, vel, 0.01 * demos.v_max) / count;
    }
  }
  return errors;
}

double merging_band_width(Mixture initial, const PreprocessedDemos& demos,
                          const TrainParameters& params,
                          const std::vector<Eigen::VectorXd>& starts) {
  std::vector<double> widths = params.band_widths;
  std::sort(widths.begin(), widths.end(), std::greater<>());
  for (const double w : widths) {
    if (w <= params.band_width) break;
    initial.packed.field.band_width = w;
    const IntegrationSettings settings = integration_settings(initial, demos, params);
    if (simulate(initial, starts, settings, true).all()) return w;
  }
  return params.band_width;
}

BandReport select_band(Mixture& model, const MixtureBuilder& builder,
                       const PreprocessedDemos& demos, const AlignedDemos& aligned,
                       const TrainParameters& params, const StabilityChecker& checker,
                       const std::vector<Eigen::VectorXd>& starts, ConvergenceResult& convergence) {
  BandReport choice;
  choice.width = choice.merged_with = model.packed.field.band_width;
  const std::vector<double>& widths = params.band_widths;
  std::vector<double> errors(widths.size(), 0.0);
  if (aligned.num_demos >= 2) errors = lodo_errors(model, builder, demos, aligned, params, widths);
  std::vector<size_t> order(widths.size());
  std::iota(order.begin(), order.end(), 0);
  // Lowest LODO error first; among equal errors (and with one demo) the wider band.
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return errors[a] != errors[b] ? errors[a] < errors[b] : widths[a] > widths[b];
  });
  for (size_t i = 0; i < widths.size(); ++i) {
    BandCandidate c;
    c.width = widths[i];
    c.lodo_error = errors[i];
    choice.candidates.push_back(c);
  }
  for (size_t i : order) {
    BandCandidate& c = choice.candidates[i];
    model.packed.field.band_width = c.width;
    const IntegrationSettings integration = integration_settings(model, demos, params);
    StabilityResult band;
    EdgeVerdicts points;
    points.points.resize(model.packed.dim, params.edge_points);
    checker.check_edge_or_band(model, points, 0, integration, band);
    c.checked = true;
    c.g = band.d2;
    if (c.g.failed == 0) {
      // At half the merges' Euler step: that step can damp a limit cycle of the band away.
      IntegrationSettings fine = integration;
      fine.dt_s *= 0.5;
      ConvergenceResult tried = simulate(model, starts, fine, true);
      c.converged = tried.converged;
      c.starts = tried.starts;
      c.certified = tried.all();
      if (c.certified || c.width == choice.merged_with) convergence = std::move(tried);
    }
    if (c.certified) {
      choice.width = c.width;
      break;
    }
  }
  model.packed.field.band_width = choice.width;
  return choice;
}

}  // namespace bmds::trainer
