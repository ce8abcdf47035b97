// The generated headers' fixed-size instantiation, the trainer's dynamic-size instantiation
// (PackedModel view) and the dense oracle agree on 10^5 sampled states per model: bitwise
// where the arithmetic is the same (double header and trainer view), otherwise within the
// rounding bounds of tests/support/rounding_bounds.hpp, derived from the two implementations'
// operation counts. Controls: small errors injected into a header's data must be caught: A^k off
// by 1e-13 in double (the earlier relative tolerance of 1e-12 let that pass), by 1e-5 in float,
// a log-normalizer off by 1e-10, log(delta K) off by 1e-3.
#include <catch2/catch.hpp>
#include <cstring>
#include <string>
#include <vector>

#include "bmds/model/packed_model.hpp"
#include "chain_d2_k8_double.hpp"
#include "chain_d2_k8_float.hpp"
#include "chain_d6_k15_double.hpp"
#include "chain_d6_k15_float.hpp"
#include "example_trained_double.hpp"
#include "example_trained_float.hpp"
#include "random_d3_k6_double.hpp"
#include "support/dense_oracle.hpp"
#include "support/rounding_bounds.hpp"
#include "support/state_samples.hpp"

namespace {

constexpr int kStates = 100000;

struct Comparison {
  int bit_mismatches = 0;         ///< double header vs trainer view: must be 0
  int rounded_disagreements = 0;  ///< region or D differ where rounding explains it
  int unexplained_disagreements = 0;
  int velocity_failures = 0;  ///< same region and D, |f - f_oracle| beyond the rounding bound
  double worst_ratio = 0;     ///< max |f - f_oracle| / bound over the agreeing states
};

template <typename View>
Comparison compare(const View& generated, const std::string& file, std::uint64_t seed) {
  using Scalar = typename View::Scalar;
  constexpr bool is_double = std::is_same_v<Scalar, double>;
  const auto model = bmds::model::read_model_file(std::string(BMDS_TEST_DATA_DIR) + "/" + file);
  const auto packed = bmds::model::pack_model(model);
  const auto trainer_view = packed.view();
  const bmds::test::RoundingBounds rounding(
      model, static_cast<double>(std::numeric_limits<Scalar>::epsilon()) / 2);
  const auto states = bmds::test::sample_states(model, kStates, seed, is_double ? 1e150 : 1e30);
  Comparison c;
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
    if (is_double &&
        (std::memcmp(gen.velocity.data(), ref.velocity.data(), sizeof(Scalar) * model.dim) != 0 ||
         gen.region != ref.region || gen.in_domain != ref.in_domain)) {
      ++c.bit_mismatches;  // same template, same operation order: must be the same bits
    }
    const auto bounds = rounding.at(xi_d, oracle);
    if (gen.region != oracle.region || gen.in_domain != oracle.in_domain) {
      if (bmds::test::within_rounding(oracle, bounds)) {
        ++c.rounded_disagreements;
      } else {
        ++c.unexplained_disagreements;
        UNSCOPED_INFO("state " << xi_d.transpose() << ": region " << gen.region << " vs "
                               << oracle.region << ", gaps " << oracle.nearest_gap << " "
                               << oracle.domain_gap << " " << oracle.plane_value);
      }
      continue;
    }
    for (int i = 0; i < model.dim; ++i) {
      const double diff = std::abs(static_cast<double>(gen.velocity[i]) - oracle.velocity[i]);
      const double ratio = diff == 0 ? 0 : diff / bounds.velocity[i];
      c.worst_ratio = std::max(c.worst_ratio, ratio);
      if (!(ratio <= 1)) {
        if (c.velocity_failures == 0) {
          UNSCOPED_INFO("state " << xi_d.transpose() << " region " << gen.region << ": |f_" << i
                                 << " - oracle| = " << diff << " > bound " << bounds.velocity[i]);
        }
        ++c.velocity_failures;
      }
    }
  }
  return c;
}

template <typename View>
void check_agrees(const View& generated, const std::string& file, std::uint64_t seed) {
  INFO(file << (std::is_same_v<typename View::Scalar, double> ? " (double)" : " (float)")
            << ", seed " << seed);
  const Comparison c = compare(generated, file, seed);
  CHECK(c.bit_mismatches == 0);
  CHECK(c.unexplained_disagreements == 0);
  CHECK(c.velocity_failures == 0);
  // Rounding decides few states: the bands around the boundaries are thin.
  CHECK(c.rounded_disagreements <= kStates / 1000);
  WARN(file << ": worst |f - f_oracle| / rounding bound " << c.worst_ratio << ", "
            << c.rounded_disagreements << " region or D disagreements within rounding");
}

/// A generated view's data copied into arrays this test owns, to inject errors into.
template <typename View>
struct Copy {
  using Scalar = typename View::Scalar;
  std::vector<Scalar> target, mu_x, inv_chol, log_norm, a, b, normal;
  Scalar log_delta_k;
  View original;  ///< the tree and the field's form, shared with the generated view
  explicit Copy(const View& m) : log_delta_k(m.log_delta_k), original(m) {
    const int d = View::Dim, k = m.num_gaussians;
    target.assign(m.target, m.target + d);
    mu_x.assign(m.mu_x, m.mu_x + k * d);
    inv_chol.assign(m.inv_chol, m.inv_chol + k * d * d);
    log_norm.assign(m.log_norm, m.log_norm + k);
    a.assign(m.A, m.A + k * d * d);
    b.assign(m.B, m.B + k * d);
    normal.assign(m.normal, m.normal + k * d);
  }
  View view() const {
    View v = original;
    v.target = target.data();
    v.mu_x = mu_x.data();
    v.inv_chol = inv_chol.data();
    v.log_norm = log_norm.data();
    v.A = a.data();
    v.B = b.data();
    v.normal = normal.data();
    v.log_delta_k = log_delta_k;
    return v;
  }
};

}  // namespace

TEST_CASE("generated double headers agree with the trainer's view (bitwise) and the oracle") {
  check_agrees(chain2::kModel, "chain_d2_k8.json", 101);
  check_agrees(chain6::kModel, "chain_d6_k15.json", 102);
  check_agrees(random3::kModel, "random_d3_k6.json", 103);
  check_agrees(example::kModel, "example_trained.json", 104);  // trained by bmds train
}

TEST_CASE("generated float headers agree with the trainer's double view and the oracle") {
  check_agrees(chain2f::kModel, "chain_d2_k8.json", 201);
  check_agrees(chain6f::kModel, "chain_d6_k15.json", 202);
  check_agrees(examplef::kModel, "example_trained.json", 203);
}

TEST_CASE("controls: small errors injected into a header's data are caught") {
  const auto report = [](const char* what, const Comparison& c) {
    WARN(what << ": " << c.velocity_failures << " velocity components beyond the bound, "
              << c.unexplained_disagreements << " unexplained region or D disagreements");
  };
  SECTION("A^k off by 1e-13 (double)") {
    Copy<chain6::View> copy(chain6::kModel);
    for (double& a : copy.a) a *= 1 + 1e-13;
    const Comparison c = compare(copy.view(), "chain_d6_k15.json", 102);
    report("A x (1 + 1e-13)", c);
    CHECK(c.velocity_failures > kStates / 10);
  }
  SECTION("one log-normalizer off by 1e-10 (double)") {
    Copy<chain6::View> copy(chain6::kModel);
    copy.log_norm[7] += 1e-10;
    const Comparison c = compare(copy.view(), "chain_d6_k15.json", 102);
    report("log_norm[7] + 1e-10", c);
    CHECK(c.velocity_failures > 100);
  }
  SECTION("D's threshold off by 1e-3 (double)") {
    Copy<chain2::View> copy(chain2::kModel);
    copy.log_delta_k += 1e-3;
    const Comparison c = compare(copy.view(), "chain_d2_k8.json", 101);
    report("log(delta K) + 1e-3", c);
    CHECK(c.unexplained_disagreements > 0);
  }
  SECTION("A^k off by 1e-5 (float)") {
    Copy<chain6f::View> copy(chain6f::kModel);
    for (float& a : copy.a) a *= 1 + 1e-5f;
    const Comparison c = compare(copy.view(), "chain_d6_k15.json", 202);
    report("A x (1 + 1e-5), float", c);
    CHECK(c.velocity_failures > kStates / 10);
  }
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
