// Properties of the runtime's evaluator and integrator on generated models: f(target) = 0
// exactly, weights sum to 1, condition (b) of Theorem 1 on sampled points, bad-input handling,
// the integration step and the streaming Stepper.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "bmds/model/condition_b.hpp"
#include "bmds/runtime/stepper.hpp"
#include "chain_d2_k8_double.hpp"
#include "chain_d2_k8_float.hpp"
#include "chain_d6_k15_double.hpp"
#include "chain_d6_k15_float.hpp"
#include "example_trained_double.hpp"
#include "example_trained_float.hpp"
#include "support/dense_oracle.hpp"
#include "support/rounding_bounds.hpp"
#include "support/state_samples.hpp"

TEMPLATE_TEST_CASE("f(target) = 0 exactly, in Omega^1 and D", "", double, float) {
  auto check = [](const auto& m) {
    using View = std::decay_t<decltype(m)>;
    bmds::StateVector<typename View::Scalar, View::Dim> xi;
    for (int i = 0; i < View::Dim; ++i) xi[i] = m.target[i];
    const auto e = bmds::evaluate(m, xi);
    CHECK(e.status == bmds::Status::kOk);
    CHECK(e.region == 1);
    CHECK(e.in_domain);
    for (int i = 0; i < View::Dim; ++i) CHECK(e.velocity[i] == 0);
    const auto s = bmds::integrate_step(m, xi, typename View::Scalar(0.001));
    for (int i = 0; i < View::Dim; ++i) CHECK(s.next[i] == xi[i]);
  };
  if constexpr (std::is_same_v<TestType, double>) {
    check(chain2::kModel);
    check(chain6::kModel);
    check(example::kModel);
  } else {
    check(chain2f::kModel);
    check(chain6f::kModel);
    check(examplef::kModel);
  }
}

TEST_CASE("the weights sum to 1: with every A^k = 0 and B^k = c, f = c to rounding") {
  // Same K Gaussians as chain6, affine parts replaced: Eq. 10's pair blend and Eq. 7's blend
  // over all K must both reproduce the constant. The error budgets (u = 2^-53): the pair's
  // weights 1/(1 + e) and e/(1 + e) sum to 1 within 3 u (1 + e, the division, the product),
  // the blend w_lo c + w_hi c adds 2 u: 5 u |c|. Eq. 7: the K weights e_k / sum share the
  // rounded sum, so they sum to 1 within (K - 1) u (the sum) + u (the divisions), and the K
  // products and K additions of f add 2 K u: (3 K + 1) u |c|.
  const auto& m = chain6::kModel;
  static double zero_a[chain6::kNumGaussians * 36] = {};
  static double const_b[chain6::kNumGaussians * 6];
  for (int i = 0; i < chain6::kNumGaussians * 6; ++i) const_b[i] = 0.25 + 0.125 * (i % 6);
  bmds::ModelView<double, 6, chain6::kNumGaussians> flat = m;
  flat.A = zero_a;
  flat.B = const_b;
  const std::uint64_t seed = 31;
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  const double u = std::numeric_limits<double>::epsilon() / 2;
  int in_blend = 0;
  for (int n = 0; n < 20000; ++n) {
    const int k = static_cast<int>(rng() % chain6::kNumGaussians);
    bmds::StateVector<double, 6> xi;
    for (int i = 0; i < 6; ++i) {
      xi[i] = m.target[i] + m.mu_x[k * 6 + i] + 0.05 * bmds::test::rough_normal(rng);
    }
    const auto e = bmds::evaluate(flat, xi);
    const auto g = bmds::evaluate_gmr(flat, xi);
    if (!e.in_domain) continue;
    ++in_blend;
    for (int i = 0; i < 6; ++i) {
      CHECK(std::abs(e.velocity[i] - const_b[i]) <= 5 * u * const_b[i]);
      CHECK(std::abs(g.velocity[i] - const_b[i]) <=
            (3 * chain6::kNumGaussians + 1) * u * const_b[i]);
    }
  }
  CHECK(in_blend > 10000);
}

TEMPLATE_TEST_CASE("condition (b) of Theorem 1 holds on sampled points of D", "", double, float) {
  // Points whose region or D membership rounding decides (tests/support/rounding_bounds.hpp) are
  // not judged: f jumps there. Elsewhere the value must be > 0; in Omega^1, where f vanishes at
  // the target and is only A x plus the rounding residue of the blend near it, > -(its
  // rounding): sum_i |x_i| V_i (V the bound on f's rounding) + d u sum_i |x_i f_i|.
  auto check = [](const auto& m, const char* file, std::uint64_t seed) {
    using View = std::decay_t<decltype(m)>;
    using S = typename View::Scalar;
    constexpr int d = View::Dim;
    INFO(file << ", seed " << seed);
    const auto model = bmds::model::read_model_file(std::string(BMDS_TEST_DATA_DIR) + "/" + file);
    const double u = static_cast<double>(std::numeric_limits<S>::epsilon()) / 2;
    const bmds::test::RoundingBounds rounding(model, u);
    int judged = 0;
    for (const auto& state : bmds::test::sample_states(model, 20000, seed, 1e3)) {
      S x[d];
      bool at_target = true;
      for (int i = 0; i < d; ++i) {
        x[i] = static_cast<S>(state[i] - model.target[i]);
        at_target = at_target && x[i] == S(0);
      }
      if (at_target) continue;  // (b) is about xi != xi*
      const auto e = bmds::evaluate_centred(m, x);
      if (!e.in_domain) continue;
      Eigen::VectorXd xd(d);
      for (int i = 0; i < d; ++i) xd[i] = static_cast<double>(x[i]) + model.target[i];
      const auto o = bmds::test::oracle_evaluate(model, xd);
      const auto bounds = rounding.at(xd, o);
      if (bmds::test::within_rounding(o, bounds)) continue;
      const int r = e.region - 1;
      const S value =
          bmds::model::condition_b(m, bmds::subregion_of(e), x, e.velocity.data()).value;
      double tolerance = 0;  // Omega^1's -x . f vanishes at the target: its rounding
      if (r == 0) {
        for (int i = 0; i < d; ++i) {
          const double xi_abs = std::abs(static_cast<double>(x[i]));
          tolerance +=
              xi_abs * (bounds.velocity[i] + d * u * std::abs(static_cast<double>(e.velocity[i])));
        }
      }
      ++judged;
      INFO("region " << e.region << " at " << xd.transpose() << ": " << value << ", tolerance "
                     << tolerance);
      REQUIRE(static_cast<double>(value) > -tolerance);
      if (r != 0) REQUIRE(value > 0);
    }
    CHECK(judged > 5000);
  };
  if constexpr (std::is_same_v<TestType, double>) {
    check(chain2::kModel, "chain_d2_k8.json", 41);
    check(chain6::kModel, "chain_d6_k15.json", 42);
    check(example::kModel, "example_trained.json", 45);
  } else {
    check(chain2f::kModel, "chain_d2_k8.json", 43);
    check(chain6f::kModel, "chain_d6_k15.json", 44);
    check(examplef::kModel, "example_trained.json", 46);
  }
}

TEST_CASE("NaN/Inf states give a status error and a zero velocity") {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (double b : bad) {
    for (int i = 0; i < 2; ++i) {
      chain2::State xi(0.3, 0.1);
      xi[i] = b;
      const auto e = chain2::evaluate(xi);
      CHECK(e.status == bmds::Status::kNonFiniteState);
      CHECK(e.velocity.isZero(0.0));
      const auto s = chain2::integrate_step(xi, 0.001);
      CHECK(s.evaluation.status == bmds::Status::kNonFiniteState);
      CHECK(s.evaluation.velocity.isZero(0.0));
    }
  }
  chain2::State ok(0.3, 0.1);
  CHECK(chain2::integrate_step(ok, std::nan("")).evaluation.status ==
        bmds::Status::kNonFiniteState);
  CHECK(chain2::integrate_step(ok, -0.001).evaluation.status == bmds::Status::kNonFiniteState);
}

TEST_CASE("far outside D (|xi| up to 1e150) the velocity is the finite fallback A^1 xi") {
  for (double scale : {1e3, 1e10, 1e50, 1e100, 1e150}) {
    INFO("scale " << scale);
    chain6::State xi;
    for (int i = 0; i < 6; ++i) xi[i] = (i % 2 ? -scale : scale) * (1 + 0.1 * i);
    const auto e = chain6::evaluate(xi);
    REQUIRE(e.status == bmds::Status::kOk);
    CHECK(!e.in_domain);
    CHECK(e.region == 0);
    for (int i = 0; i < 6; ++i) {
      double want = 0;
      for (int j = 0; j < 6; ++j) want += chain6::kA[i * 6 + j] * (xi[j] - chain6::kTarget[j]);
      CHECK(std::isfinite(e.velocity[i]));
      CHECK(e.velocity[i] == want);
    }
  }
  chain2f::State xf(1e30f, -1e30f);
  const auto ef = chain2f::evaluate(xf);
  CHECK(ef.status == bmds::Status::kOk);
  CHECK(!ef.in_domain);
  CHECK(ef.velocity.allFinite());
}

TEST_CASE("integrate_step: Euler step, optional speed limit") {
  const chain2::State xi(0.6, -0.2);
  const auto free = chain2::integrate_step(xi, 0.01);
  const auto e = chain2::evaluate(xi);
  REQUIRE(free.evaluation.status == bmds::Status::kOk);
  CHECK(!free.speed_limited);
  for (int i = 0; i < 2; ++i) CHECK(free.next[i] == xi[i] + 0.01 * e.velocity[i]);
  const double speed = e.velocity.norm();
  REQUIRE(speed > 0.1);
  const auto limited = chain2::integrate_step(xi, 0.01, 0.1);
  CHECK(limited.speed_limited);
  CHECK(limited.evaluation.velocity.norm() == Approx(0.1).epsilon(1e-15));
  CHECK(limited.evaluation.velocity.normalized().isApprox(e.velocity.normalized(), 1e-15));
  const auto loose = chain2::integrate_step(xi, 0.01, 10 * speed);
  CHECK(!loose.speed_limited);
  // Limit with huge velocities (far away): no overflow in the norm.
  const chain2::State far(1e200, 1e200);
  const auto big = chain2::integrate_step(far, 0.001, 1.0);
  CHECK(big.speed_limited);
  CHECK(big.evaluation.velocity.norm() == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("closed loop at 1 kHz from the chain's start reaches the target") {
  for (int k : {2, 5, 7}) {
    chain2::State xi;
    for (int i = 0; i < 2; ++i) xi[i] = chain2::kTarget[i] + chain2::kMuX[k * 2 + i];
    int n = 0;
    for (; n < 20000; ++n) {
      xi = chain2::integrate_step(xi, 0.001).next;
      if ((xi - chain2::State(chain2::kTarget[0], chain2::kTarget[1])).norm() < 1e-3) break;
    }
    INFO("start at G^" << k + 1 << ", steps " << n);
    CHECK(n < 20000);
  }
}

TEST_CASE("Stepper: reset, period lookahead, held setpoints on bad input, counters") {
  bmds::StepperConfig<double> config;
  config.period_us = 1000;
  config.max_speed_per_s = 0.5;
  bmds::Stepper<chain2::View> stepper(chain2::kModel, config);
  const chain2::State start(chain2::kTarget[0] + 0.5, chain2::kTarget[1] + 0.1);

  auto before = stepper.step(0, start);
  CHECK(before.status == bmds::StepStatus::kNotReset);
  CHECK(before.setpoint == start);

  stepper.reset(start, 1'000'000);
  auto out = stepper.step(1'001'000, start);
  REQUIRE(out.status == bmds::StepStatus::kOk);
  const auto expected = bmds::integrate_step(chain2::kModel, start, 0.001, 0.5);
  CHECK(out.setpoint == expected.next);
  CHECK(out.velocity == expected.evaluation.velocity);
  CHECK(out.region == expected.evaluation.region);

  const auto held = out.setpoint;
  chain2::State nan_state(std::nan(""), 0.0);
  out = stepper.step(1'002'000, nan_state);
  CHECK(out.status == bmds::StepStatus::kNonFiniteState);
  CHECK(out.setpoint == held);
  CHECK(out.velocity.isZero(0.0));

  out = stepper.step(1'001'500, start);  // time went backwards
  CHECK(out.status == bmds::StepStatus::kTimeWentBackwards);
  CHECK(out.setpoint == held);
  CHECK(stepper.rejected_steps() == 3);

  CHECK(stepper.late_steps() == 0);
  out = stepper.step(1'010'000, start);  // 8 ms after the last accepted step
  CHECK(out.status == bmds::StepStatus::kOk);
  CHECK(stepper.late_steps() == 1);

  // Streaming a closed loop on virtual time reaches the target.
  chain2::State xi = start;
  std::int64_t now_us = 2'000'000;
  stepper.reset(xi, now_us);
  for (int n = 0; n < 10000; ++n) {
    now_us += 1000;
    xi = stepper.step(now_us, xi).setpoint;
  }
  CHECK((xi - chain2::State(chain2::kTarget[0], chain2::kTarget[1])).norm() < 1e-3);
  CHECK(stepper.late_steps() == 1);
}
