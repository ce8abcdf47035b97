#include "bmds/model/validate_model.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <sstream>

#include "bmds/model/condition_b.hpp"
#include "bmds/model/field_digest.hpp"
#include "bmds/model/input_error.hpp"
#include "bmds/model/mixture_density.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/model/printable.hpp"
#include "bmds/runtime/evaluate.hpp"

namespace bmds::model {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::string gaussian_field(int k, const std::string& key) {
  return "gaussians[" + std::to_string(k) + "]." + key;
}

std::string number_text(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

// Relative agreement of two arrays, scaled by the larger norm (and 1 for near-zero ones).
bool close(const MatrixXd& got, const MatrixXd& want, double tolerance) {
  const double scale = std::max({got.norm(), want.norm(), 1e-300});
  return (got - want).norm() <= tolerance * scale;
}

// Boundary band of the sampled checks: a point whose region or D membership would flip under a
// relative perturbation of 1e-9 of the quantities that decide them is not judged (the
// conditions are strict inequalities between open regions; on the boundaries f may jump).
constexpr double kBand = 1e-9;

struct Sampler {
  const ModelFile& model;
  const PackedView view;
  std::mt19937_64 rng;
  ValidationReport report;
  int failures_b = 0, failures_c = 0;
  double log_core_ratio = 0;  ///< (b) is checked where log p >= log delta + this
  std::string first_failure;

  // log_n: log N_k(x) for every k (log_densities).
  bool on_boundary(const double* x, const double* log_n,
                   const Evaluation<double, Eigen::Dynamic>& e) const {
    const int num_k = view.num_gaussians;
    double best = -HUGE_VAL, second = -HUGE_VAL;
    int nearest = 0;
    for (int k = 0; k < num_k; ++k) {
      if (log_n[k] > best) {
        second = best;
        best = log_n[k];
        nearest = k;
      } else if (log_n[k] > second) {
        second = log_n[k];
      }
    }
    if (best - second <= kBand * (1.0 + std::abs(best))) return true;  // tie for nearest
    const double log_p = log_mixture_density(log_n, num_k);
    const double log_delta = view.log_delta_k - std::log(static_cast<double>(num_k));
    if (std::abs(log_p - log_delta) <= kBand * (1.0 + std::abs(log_p))) return true;
    if (nearest > 0 && e.in_domain) {
      const int d = view.dim;
      double along = 0, scale = 0;
      for (int i = 0; i < d; ++i) {
        along += view.normal[nearest * d + i] * (x[i] - view.mu_x[nearest * d + i]);
        scale += std::abs(x[i]) + std::abs(view.mu_x[nearest * d + i]);
      }
      if (std::abs(along) <= kBand * scale) return true;
    }
    return false;
  }

  void log_densities(const double* x, double* log_n) const {
    for (int k = 0; k < view.num_gaussians; ++k) log_n[k] = log_density(view, k, x);
  }

  void fail(char condition, const double* x, int region, double value) {
    (condition == 'b' ? failures_b : failures_c) += 1;
    if (!first_failure.empty()) return;
    std::ostringstream out;
    out << "condition (" << condition << ") of Theorem 1 fails in Omega^" << region
        << " at xi - xi* = (";
    for (int i = 0; i < view.dim; ++i) out << (i ? ", " : "") << x[i];
    out << "): value " << value;
    first_failure = out.str();
  }

  // (b) as the trainer reads it (condition_b.hpp), on a sampled point of D's core.
  void check_b(const double* x) {
    const int d = view.dim;
    const auto e = evaluate_centred(view, x);
    if (e.status != Status::kOk || !e.in_domain) return;
    double log_n[kPackedMaxK];
    log_densities(x, log_n);
    const double log_delta = view.log_delta_k - std::log(static_cast<double>(view.num_gaussians));
    if (log_mixture_density(log_n, view.num_gaussians) < log_delta + log_core_ratio) {
      ++report.rim_skipped;
      return;
    }
    if (on_boundary(x, log_n, e)) {
      ++report.boundary_band_skipped;
      return;
    }
    double x_squared = 0;
    for (int i = 0; i < d; ++i) x_squared += x[i] * x[i];
    if (x_squared == 0.0) return;  // (a), checked exactly elsewhere
    ++report.condition_b_points;
    const double value = field_condition_b(view, x, log_n, e, 0.0).value;
    if (!(value > 0)) fail('b', x, e.region, value);
  }

  // (c): on Phi^k (k > 1) where G^k is the nearest Gaussian, Omega^k's flow crosses along v^k.
  // kSmooth: on the plane G^k drives Omega^k's pair alone (the one-sided plane blend), and that
  // pair's dynamics is what (c) is stated for; kPaper: it is f itself.
  void check_c(const double* x, int k) {
    const int d = view.dim;
    const auto e = evaluate_centred(view, x);
    if (e.status != Status::kOk || !e.in_domain || e.region != k + 1) return;
    ++report.condition_c_points;
    double log_n[kPackedMaxK], f[kMaxDim];
    log_densities(x, log_n);
    region_velocity(view, subregion_of(e), x, log_n, f);
    double value = 0;
    for (int i = 0; i < d; ++i) value += view.normal[k * d + i] * f[i];
    if (!(value > 0)) fail('c', x, e.region, value);
  }
};

// How far (in standard deviations of Sxx^k) the samples around G^k reach: 2.5, or out to where
// G^k alone still holds p at delta (D's edge as seen from G^k), whichever is farther, so that a
// domain that reaches far beyond its Gaussians is sampled where it reaches.
double sample_reach(const PackedView& view, int k, const GaussianRecord& g, int d) {
  const double peak = log_density(view, k, g.mu.head(d).data());
  const double edge_squared = 2.0 * (peak - view.log_delta_k);
  return std::max(2.5, edge_squared > 0 ? std::sqrt(edge_squared) : 0.0);
}

// (b) on samples_per_gaussian points around each Gaussian, (c) on every second one projected
// onto its plane (docs/codegen.md); the counts and the first failure go into sampler.report.
void sample_conditions(const ModelFile& model, const ValidationOptions& options, Sampler& sampler) {
  if (options.samples_per_gaussian <= 0) return;
  const int d = model.dim;
  const int num_k = static_cast<int>(model.gaussians.size());
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int k = 0; k < num_k; ++k) {
    const auto& g = model.gaussians[static_cast<std::size_t>(k)];
    std::uniform_real_distribution<double> radius(0.0, sample_reach(sampler.view, k, g, d));
    const MatrixXd chol = Eigen::LLT<MatrixXd>(g.sigma.topLeftCorner(d, d)).matrixL();
    const VectorXd mu = g.mu.head(d);
    const MatrixXd projector = MatrixXd::Identity(d, d) - g.v * g.v.transpose();
    for (int s = 0; s < options.samples_per_gaussian; ++s) {
      VectorXd z(d);
      for (int i = 0; i < d; ++i) z[i] = normal(sampler.rng);
      const double r = radius(sampler.rng) / z.norm();
      VectorXd offset = chol * z;
      offset *= r;
      const VectorXd x = mu + offset;
      sampler.check_b(x.data());
      if (k > 0 && s % 2 == 0) {
        const VectorXd on_plane = mu + projector * offset;
        sampler.check_c(on_plane.data(), k);
      }
    }
  }
  sampler.report.condition_b_failures = sampler.failures_b;
  sampler.report.condition_c_failures = sampler.failures_c;
  if (sampler.failures_b + sampler.failures_c > 0) {
    sampler.report.sampled_summary = sampler.first_failure + " (" +
                                     std::to_string(sampler.failures_b) + " of " +
                                     std::to_string(sampler.report.condition_b_points) +
                                     " points fail (b), " + std::to_string(sampler.failures_c) +
                                     " of " + std::to_string(sampler.report.condition_c_points) +
                                     " fail (c); seed " + std::to_string(options.seed) + ")";
  }
}

// More than 1% of the points checked fail: the trainer's own tolerance for (b), beyond which
// isolated sampled violations are no longer isolated.
bool exceeds_tolerance(int failures, int points) {
  return static_cast<long long>(failures) * 100 > points;
}

struct CertificateProblem {
  std::string field, problem;  // empty problem: none
  bool bound = false;          ///< it holds and its digest is this model's
};

// The certificate the training report states (report.certificate, docs/model-format.md): that
// it holds, and that it was issued for this very field (field_sha256). A file without one
// (written by hand, or by an older trainer) states nothing: the sampled checks alone judge it.
CertificateProblem stated_certificate(const ModelFile& model, const std::string& file) {
  if (!model.report.is_object() || !model.report.contains("certificate")) return {};
  const nlohmann::json& c = model.report["certificate"];
  if (!c.is_object() || !c.contains("holds") || !c["holds"].is_boolean()) {
    throw InputError(file, 0, "report.certificate.holds", "must be true or false");
  }
  if (!c["holds"].get<bool>()) {
    std::string why = "the training certificate does not hold";
    if (c.contains("reason") && c["reason"].is_string()) {
      why += ": " + printable(c["reason"].get<std::string>(), 200);
    }
    return {"report.certificate.holds", why};
  }
  if (!c.contains("field_sha256")) return {};
  const char* field = "report.certificate.field_sha256";
  if (!c["field_sha256"].is_string()) throw InputError(file, 0, field, "must be a string");
  if (c["field_sha256"].get<std::string>() != field_digest(model)) {
    return {field,
            "the certificate was issued for another field: the model's numbers were changed "
            "after training"};
  }
  return {"", "", true};
}

}  // namespace

ValidationReport validate_model(const ModelFile& model, const std::string& file,
                                const ValidationOptions& options) {
  const int d = model.dim;
  const int num_k = static_cast<int>(model.gaussians.size());
  const auto refuse = [&](const std::string& field, const std::string& problem) {
    throw InputError(file, 0, field, problem);
  };
  if (d < 1 || d > kMaxDim) refuse("dim", "must be 1.." + std::to_string(kMaxDim));
  if (num_k < 1) refuse("gaussians", "a model needs at least one Gaussian");
  if (num_k > kPackedMaxK) {
    refuse("gaussians",
           std::to_string(num_k) + " Gaussians, above the limit of " + std::to_string(kPackedMaxK));
  }
  if (model.target.size() != d) refuse("target", "expected " + std::to_string(d) + " numbers");
  if (!model.target.allFinite()) refuse("target", "not finite");
  if (!(model.delta > 0) || !std::isfinite(model.delta)) refuse("delta", "must be > 0 and finite");
  if (!(model.alpha > 0 && model.alpha <= 1)) refuse("alpha", "must lie in (0, 1]");

  for (int k = 0; k < num_k; ++k) {
    const auto& g = model.gaussians[static_cast<std::size_t>(k)];
    if (g.mu.size() != 2 * d || g.sigma.rows() != 2 * d || g.sigma.cols() != 2 * d ||
        g.A.rows() != d || g.A.cols() != d || g.B.size() != d || g.v.size() != d) {
      refuse(gaussian_field(k, ""), "shapes disagree with dim = " + std::to_string(d));
    }
    if (!g.mu.allFinite() || !g.sigma.allFinite() || !g.A.allFinite() || !g.B.allFinite() ||
        !g.v.allFinite()) {
      refuse(gaussian_field(k, ""), "holds a NaN or an infinity");
    }
    if (!close(g.sigma, g.sigma.transpose(), 1e-12)) {
      refuse(gaussian_field(k, "sigma"), "not symmetric");
    }
    Eigen::LLT<MatrixXd> llt_full(g.sigma);
    if (llt_full.info() != Eigen::Success) {
      refuse(gaussian_field(k, "sigma"), "not positive definite");
    }
    const MatrixXd sxx = g.sigma.topLeftCorner(d, d);
    Eigen::LLT<MatrixXd> llt(sxx);
    if (llt.info() != Eigen::Success) {
      refuse(gaussian_field(k, "sigma"), "position block Sxx not positive definite");
    }
    if (std::abs(g.v.norm() - 1.0) > 1e-9) {
      refuse(gaussian_field(k, "v"), "not a unit vector (|v| = " + number_text(g.v.norm()) + ")");
    }
    if (k > 0) {  // G^1's A and B come from its own construction (docs/interpretation.md)
      const MatrixXd svx = g.sigma.bottomLeftCorner(d, d);
      const MatrixXd a_from_sigma = llt.solve(svx.transpose()).transpose();
      if (!close(g.A, a_from_sigma, 1e-8)) {
        refuse(gaussian_field(k, "A"), "disagrees with Svx Sxx^-1 of its sigma (Eq. 7)");
      }
      const VectorXd b_from_mu = g.mu.tail(d) - g.A * g.mu.head(d);
      if (!close(g.B, b_from_mu, 1e-8)) {
        refuse(gaussian_field(k, "B"), "disagrees with mu_v - A mu_x (Eq. 7)");
      }
    }
  }
  const auto& g1 = model.gaussians.front();
  if (!g1.mu.head(d).isZero(0.0)) {
    refuse(gaussian_field(0, "mu"), "G^1 must sit at the target: mu_x^1 = 0 (condition (a))");
  }
  // (e): x^T A^1 x < 0 for x != 0, i.e. the symmetric part negative definite.
  const MatrixXd sym = 0.5 * (g1.A + g1.A.transpose());
  const double max_eig = Eigen::SelfAdjointEigenSolver<MatrixXd>(sym).eigenvalues().maxCoeff();
  // Conditions of Theorem 1 that fail leave the model well-formed but uncertified: the first
  // one found is the certificate's problem (refused below unless !require_certificate).
  std::string certificate_field, certificate_problem;
  const auto uncertified = [&](const std::string& field, const std::string& problem) {
    if (!certificate_problem.empty()) return;
    certificate_field = field;
    certificate_problem = problem;
  };
  const CertificateProblem stated = stated_certificate(model, file);
  if (!stated.problem.empty()) uncertified(stated.field, stated.problem);
  if (!(max_eig < 0)) {
    uncertified(gaussian_field(0, "A"),
                "condition (e) of Theorem 1 fails: the symmetric part of A^1 has eigenvalue " +
                    number_text(max_eig) + " >= 0");
  }

  const model::PackedModel packed = model::pack_model(model);
  const model::PackedView view = packed.view();
  // (a): the evaluated blend at the target vanishes (up to rounding), in Omega^1 and D.
  {
    const double zero[kMaxDim] = {};
    const auto e = evaluate_centred(view, zero);
    double scale = 0;
    for (const auto& g : model.gaussians) scale = std::max(scale, g.B.cwiseAbs().maxCoeff());
    if (!e.in_domain || e.region != 1) {
      uncertified("gaussians",
                  "condition (a) of Theorem 1: the target is not in Omega^1 and D "
                  "(region " +
                      std::to_string(e.region) + ")");
    } else if (!(e.velocity.cwiseAbs().maxCoeff() <= 1e-9 * std::max(scale, 1e-300))) {
      uncertified(gaussian_field(0, "B"),
                  "condition (a) of Theorem 1: f(0) = " + number_text(e.velocity.norm()) +
                      " != 0 (B^1 must cancel G^2's bias at the target)");
    }
  }

  Sampler sampler{model, view, std::mt19937_64(options.seed), {}, 0, 0, 0, {}};
  // A certificate bound to this field (its digest covers the ratio) states (b) in D's core.
  if (stated.problem.empty() && stated.bound) {
    sampler.log_core_ratio = std::log(std::max(1.0, certified_core_ratio(model)));
  }
  sample_conditions(model, options, sampler);
  ValidationReport& report = sampler.report;
  if (options.strict && !report.sampled_summary.empty())
    refuse("gaussians", report.sampled_summary);
  if (exceeds_tolerance(report.condition_b_failures, report.condition_b_points) ||
      exceeds_tolerance(report.condition_c_failures, report.condition_c_points)) {
    uncertified("gaussians", report.sampled_summary);
  }
  report.certificate_field = certificate_field;
  report.certificate_problem = certificate_problem;
  if (!report.certificate_problem.empty() && options.require_certificate) {
    refuse(report.certificate_field, report.certificate_problem);
  }
  return report;
}

}  // namespace bmds::model
