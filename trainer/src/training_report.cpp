// The typed training report as the model file's "parameters" and "report" objects
// (docs/model-format.md).
#include "bmds/trainer/training_report.hpp"

#include <nlohmann/json.hpp>

namespace bmds::trainer {
namespace {

using nlohmann::json;

json vector_json(const Eigen::VectorXd& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

json count_json(const ConditionCount& c) {
  return {{"checked", c.checked}, {"failed", c.failed}, {"boundary", c.boundary}};
}

json rejections_json(const RejectionCounts& r) {
  return {
      {"accuracy", r.accuracy},      {"a", r.a}, {"b", r.b}, {"c", r.c}, {"d2", r.d2}, {"e", r.e},
      {"convergence", r.convergence}};
}

json restart_json(const RestartReport& r) {
  return {{"K", r.K},
          {"e_bar", r.e_bar},
          {"e_bar_literal", r.e_bar_literal},
          {"merge_attempts", r.merges.attempts},
          {"merges_accepted", r.merges.accepted},
          {"backtracked_merges", r.merges.backtracked},
          {"rejections", rejections_json(r.merges.rejections)}};
}

// The counts of one check set, merged into `out`.
void add_counts(const CheckCounts& c, json& out) {
  out["b"] = count_json(c.b);
  out["c"] = count_json(c.c);
  out["c_other_side"] = count_json(c.c_other_side);
  out["d2"] = count_json(c.d2);
  out["edge_points"] = c.edge_points;
}

json validation_json(const ValidationReport& v) {
  json out = {{"points", v.points},
              {"seed", v.seed},
              {"a", v.a},
              {"e", v.e},
              {"b_rim_points", v.b_rim_points},
              {"initial_b", count_json(v.initial_b)},
              {"b_new", v.b_new},
              {"round", v.round}};
  add_counts(v.counts, out);
  return out;
}

json certificate_json(const CertificateReport& c) {
  return {{"holds", c.holds},
          {"b_failed", c.b_failed},
          {"b_allowed", c.b_allowed},
          {"b_new", c.b_new},
          {"reason", c.reason}};
}

json convergence_json(const ConvergenceReport& c) {
  return {{"starts", c.starts}, {"converged", c.converged}, {"slowest_s", c.slowest_s},
          {"dt_s", c.dt_s},     {"radius", c.radius},       {"domain_switches", c.domain_switches}};
}

json repair_json(const RepairReport& r) {
  json gaussians = json::array();
  for (const RepairedGaussian& g : r.gaussians) {
    gaussians.push_back(
        {{"samples", {g.first_sample, g.last_sample}}, {"rho_x_scale", g.rho_x_scale}});
  }
  return {{"rounds", r.rounds},
          {"initial_failure", r.failure},
          {"initial_b", count_json(r.b)},
          {"initial_c", count_json(r.c)},
          {"initial_d1_failed", r.d1_failed},
          {"gaussians", gaussians}};
}

json band_json(const BandReport& band) {
  json candidates = json::array();
  for (const BandCandidate& c : band.candidates) {
    json one = {{"band_width", c.width}, {"lodo_error", c.lodo_error}, {"checked", c.checked}};
    if (c.checked) {
      one["certified"] = c.certified;
      one["g"] = count_json(c.g);
      one["converged"] = c.converged;
      one["starts"] = c.starts;
    }
    candidates.push_back(one);
  }
  return {
      {"band_width", band.width}, {"merged_with", band.merged_with}, {"candidates", candidates}};
}

json parameters_json(const TrainingReport& r) {
  const TrainParameters& p = r.parameters;
  return {{"T", p.num_samples},
          {"restarts", p.restarts},
          {"seed", p.seed},
          {"r", p.r},
          {"q", p.q},
          {"eps", p.eps},
          {"e_max", r.e_max},
          {"e_max_given", p.e_max.has_value()},
          {"error_gate", p.literal_error_gate ? "literal" : "mean_sqrt"},
          {"alpha", p.alpha},
          {"rho_x", p.rho_x},
          {"rho_x_few", p.rho_x_few},
          {"rho_v", p.rho_v},
          {"ridge", p.ridge},
          {"a1_clip", p.a1_clip},
          {"start_speed_fraction", p.start_speed_fraction},
          {"end_fraction", p.end_fraction},
          {"start_fraction", p.start_fraction},
          {"check_set", r.check_set.kind},
          {"check_points", r.check_set.points},
          {"check_points_added", r.check_set.added},
          {"plane_points_added", r.check_set.plane_points_added},
          {"check_seed", r.check_set.seed},
          {"plane_points", p.plane_points},
          {"edge_points", p.edge_points},
          {"validation_points", p.validation_points},
          {"validation_rounds", p.validation_rounds},
          {"converge_radius", p.converge_radius},
          {"convergence_time", p.convergence_time},
          {"b_core", p.b_core.value_or(p.alpha)},
          {"retry_changed", p.context_keys.value_or(false)},
          {"repair", p.repair},
          {"repair_rounds", p.repair_rounds},
          {"repair_factor", p.repair_factor},
          {"smooth_field", p.smooth_field},
          {"plane_softness", p.plane_softness},
          {"speed_cap", p.speed_cap},
          {"lyapunov", p.lyapunov.value_or(false)},
          {"descent_rate", p.descent_rate},
          {"descent_radius", p.descent_radius},
          {"band_width", p.band_width},
          {"band_widths", p.band_widths}};
}

json report_json(const TrainingReport& r) {
  json restarts = json::array();
  for (const RestartReport& o : r.restarts) restarts.push_back(restart_json(o));
  json initial_checks = json::object();
  add_counts(r.initial_checks, initial_checks);
  return {{"K", r.K},
          {"K_initial", r.K_initial},
          {"e_bar", r.e_bar},
          {"e_bar_literal", r.e_bar_literal},
          {"e_bar_initial", r.e_bar_initial},
          {"e_bar_literal_initial", r.e_bar_literal_initial},
          {"repair", repair_json(r.repair)},
          {"e_max", r.e_max},
          {"merge_attempts", r.merges.attempts},
          {"merges_accepted", r.merges.accepted},
          {"rejections", rejections_json(r.merges.rejections)},
          {"restarts", restarts},
          {"a1_spectral_radius_initial", r.a1_spectral_radius_initial},
          {"a1_spectral_radius", r.a1_spectral_radius},
          {"a1_max_sym_eigenvalue", r.a1_max_sym_eigenvalue},
          {"initial_checks", initial_checks},
          {"validation", validation_json(r.validation)},
          {"certificate", certificate_json(r.certificate)},
          {"convergence", convergence_json(r.convergence)},
          {"band_selection", band_json(r.band)},
          {"preprocessing",
           {{"dropped_leading", r.dropped_leading}, {"dropped_stationary", r.dropped_stationary}}},
          {"box_min", vector_json(r.box_min)},
          {"box_max", vector_json(r.box_max)},
          {"demos", r.demos},
          {"patterns", r.patterns},
          {"warnings", r.warnings}};
}

}  // namespace

void record_training(const TrainingReport& report, model::ModelFile& file) {
  file.parameters = parameters_json(report);
  file.report = report_json(report);
}

}  // namespace bmds::trainer
