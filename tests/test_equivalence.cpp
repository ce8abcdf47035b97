// The generated headers' fixed-size instantiation, the trainer's dynamic-size instantiation
// (PackedModel view) and the dense oracle agree on 10^5 sampled states per model.
#include <catch2/catch.hpp>
#include <cstring>
#include <string>

#include "bmds/model/packed_model.hpp"
#include "chain_d2_k8_double.hpp"
#include "chain_d2_k8_float.hpp"
#include "chain_d6_k15_double.hpp"
#include "chain_d6_k15_float.hpp"
#include "example_trained_double.hpp"
#include "example_trained_float.hpp"
#include "random_d3_k6_double.hpp"
#include "support/dense_oracle.hpp"
#include "support/state_samples.hpp"

namespace {

constexpr int kStates = 100000;

struct Tolerances {
  double velocity_rel;  ///< |diff| <= this * max(|f|, term scale)
  double band;          ///< boundary band for region / D disagreements (see below)
};

// The boundary band: a region or D disagreement is allowed only where a perturbation of
// relative size `band` of the deciding quantity flips the decision: |log N_j - log N_i| <=
// band (1 + |log N_j|) for the nearest pair, |log p - log delta| <= band (1 + |log delta|),
// or |v^j . (xi - mu^j)| <= band (|xi| + |mu^j|). These sets have measure zero as band -> 0.
bool in_band(const bmds::test::OracleResult& o, double log_delta, double band) {
  return std::abs(o.nearest_gap) <= band * (1 + std::abs(log_delta) + 50) ||
         std::abs(o.domain_gap) <= band * (1 + std::abs(log_delta)) ||
         std::abs(o.plane_gap) <= band;
}

template <typename View>
void check_model(const View& generated, const std::string& file, const Tolerances& tol,
                 std::uint64_t seed) {
  using Scalar = typename View::Scalar;
  constexpr bool is_double = std::is_same_v<Scalar, double>;
  const auto model = bmds::model::read_model_file(std::string(BMDS_TEST_DATA_DIR) + "/" + file);
  const auto packed = bmds::model::pack_model(model);
  const auto trainer_view = packed.view();
  INFO(file << (is_double ? " (double)" : " (float)") << ", seed " << seed);
  const auto states = bmds::test::sample_states(model, kStates, seed, is_double ? 1e150 : 1e30);
  const double log_delta = std::log(model.delta);
  int band_disagreements = 0, trainer_band_disagreements = 0, bit_mismatches = 0;
  double worst_rel = 0;
  for (const auto& state : states) {
    bmds::StateVector<Scalar, View::Dim> xi;
    for (int i = 0; i < model.dim; ++i) xi[i] = static_cast<Scalar>(state[i]);
    Eigen::VectorXd xi_d(model.dim);  // the state the generated model saw, in double
    for (int i = 0; i < model.dim; ++i) xi_d[i] = static_cast<double>(xi[i]);
    const auto gen = bmds::evaluate(generated, xi);
    const auto ref = bmds::evaluate(trainer_view, bmds::StateVector<double, Eigen::Dynamic>(xi_d));
    const auto oracle = bmds::test::oracle_evaluate(model, xi_d);
    REQUIRE(gen.status == bmds::Status::kOk);
    REQUIRE(ref.status == bmds::Status::kOk);
    if constexpr (is_double) {
      // Same template, same operation order: the two instantiations give the same bits.
      if (std::memcmp(gen.velocity.data(), ref.velocity.data(), sizeof(double) * model.dim) != 0 ||
          gen.region != ref.region || gen.in_domain != ref.in_domain) {
        ++bit_mismatches;
      }
    } else if (gen.region != ref.region || gen.in_domain != ref.in_domain) {
      CHECK(in_band(oracle, log_delta, tol.band));
      ++trainer_band_disagreements;
      continue;
    }
    if (gen.region != oracle.region || gen.in_domain != oracle.in_domain) {
      INFO("state " << xi_d.transpose() << " regions " << gen.region << " vs " << oracle.region
                    << ", gaps " << oracle.nearest_gap << " " << oracle.domain_gap << " "
                    << oracle.plane_gap);
      CHECK(in_band(oracle, log_delta, tol.band));
      ++band_disagreements;
      continue;
    }
    double diff = 0;
    for (int i = 0; i < model.dim; ++i) {
      diff = std::max(diff, std::abs(static_cast<double>(gen.velocity[i]) - oracle.velocity[i]));
    }
    const double scale = std::max(oracle.velocity.cwiseAbs().maxCoeff(), oracle.term_scale);
    const double rel = scale > 0 ? diff / scale : diff;
    worst_rel = std::max(worst_rel, rel);
    if (!(rel <= tol.velocity_rel)) {
      INFO("state " << xi_d.transpose() << " region " << gen.region << " rel " << rel);
      CHECK(rel <= tol.velocity_rel);
    }
  }
  CHECK(bit_mismatches == 0);
  // Boundary disagreements must stay rare: the band is thin.
  CHECK(band_disagreements <= kStates / 1000);
  CHECK(trainer_band_disagreements <= kStates / 1000);
  WARN(file << ": worst relative velocity difference to the oracle " << worst_rel << ", "
            << band_disagreements << " band disagreements with the oracle, "
            << trainer_band_disagreements << " with the trainer");
}

}  // namespace

TEST_CASE("generated double headers agree with the trainer's view (bitwise) and the oracle") {
  const Tolerances tol{1e-12, 1e-12};
  check_model(chain2::kModel, "chain_d2_k8.json", tol, 101);
  check_model(chain6::kModel, "chain_d6_k15.json", tol, 102);
  check_model(random3::kModel, "random_d3_k6.json", tol, 103);
  check_model(example::kModel, "example_trained.json", tol, 104);  // trained by bmds train
}

TEST_CASE("generated float headers agree with the trainer's double view and the oracle") {
  const Tolerances tol{1e-5, 1e-5};
  check_model(chain2f::kModel, "chain_d2_k8.json", tol, 201);
  check_model(chain6f::kModel, "chain_d6_k15.json", tol, 202);
  check_model(examplef::kModel, "example_trained.json", tol, 203);
}

TEST_CASE("the boundary band is where ties are decided by rule: lowest k, plane side <= 0") {
  // On the plane Phi^j itself (v^j . (xi - mu^j) = 0 exactly) xi belongs to Omega^j.
  const auto& m = chain2::kModel;
  const int j = 3;                                   // 0-based index of G^4
  double x[2] = {m.mu_x[j * 2], m.mu_x[j * 2 + 1]};  // target-centred: exactly mu_x^j
  CHECK(bmds::evaluate_centred(m, x).region == j + 1);
  // Just past the plane (along v^j): Omega^(j-1), while G^j stays the nearest.
  for (int i = 0; i < 2; ++i) x[i] += 1e-9 * m.normal[j * 2 + i];
  CHECK(bmds::evaluate_centred(m, x).region == j);
  // Just before it: Omega^j.
  for (int i = 0; i < 2; ++i) x[i] -= 2e-9 * m.normal[j * 2 + i];
  CHECK(bmds::evaluate_centred(m, x).region == j + 1);
}
