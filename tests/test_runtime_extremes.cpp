// The runtime at the extremes of double and float: a finite state never yields kOk with an
// infinite or NaN velocity, and integrate_step never exceeds its speed limit.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "bmds/runtime/stepper.hpp"
#include "chain_d2_k8_double.hpp"
#include "chain_d2_k8_float.hpp"
#include "chain_d6_k15_double.hpp"
#include "chain_d6_k15_float.hpp"
#include "example_trained_double.hpp"
#include "example_trained_float.hpp"

namespace {

// Magnitudes from ordinary to the largest finite value, and the smallest ones.
template <typename Scalar>
std::vector<Scalar> magnitudes() {
  using limits = std::numeric_limits<Scalar>;
  const Scalar max = limits::max();
  return {Scalar(1),       Scalar(1e3), max / Scalar(1e6), max / Scalar(1e3),   max / Scalar(16),
          max / Scalar(2), max,         limits::min(),     limits::denorm_min()};
}

// |v|, computed in long double so that it neither overflows nor rounds at the limit's scale.
template <typename Vector>
long double norm_of(const Vector& v) {
  long double sum = 0;
  for (int i = 0; i < static_cast<int>(v.size()); ++i) {
    sum += static_cast<long double>(v[i]) * static_cast<long double>(v[i]);
  }
  return std::sqrt(sum);
}

struct Counts {
  int ok = 0, refused = 0, limited_at_overflow = 0;
};

// Every sign pattern of the first two coordinates (the rest alternate), every magnitude.
template <typename View>
Counts sweep(const View& model) {
  using Scalar = typename View::Scalar;
  using State = bmds::StateVector<Scalar, View::Dim>;
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();
  Counts counts;
  for (const Scalar m : magnitudes<Scalar>()) {
    for (int signs = 0; signs < 4; ++signs) {
      State xi;
      for (int i = 0; i < View::Dim; ++i) {
        const bool negative = i < 2 ? ((signs >> i) & 1) != 0 : i % 2 == 1;
        xi[i] = negative ? -m : m;
      }
      INFO("state (" << xi[0] << ", " << xi[1] << ", ...)");
      const auto e = bmds::evaluate(model, xi);
      if (e.status == bmds::Status::kOk) {
        ++counts.ok;
        for (int i = 0; i < View::Dim; ++i) REQUIRE(std::isfinite(e.velocity[i]));
      } else {
        ++counts.refused;
        REQUIRE(e.status == bmds::Status::kNonFiniteResult);
        REQUIRE(e.velocity.isZero(Scalar(0)));
      }
      for (const Scalar limit : {Scalar(1e-3), Scalar(1), Scalar(1e3)}) {
        INFO("speed limit " << limit);
        const auto step = bmds::integrate_step(model, xi, Scalar(1e-3), limit);
        if (step.evaluation.status != bmds::Status::kOk) {
          REQUIRE(step.evaluation.velocity.isZero(Scalar(0)));
          REQUIRE(step.next == xi);
          continue;
        }
        const long double speed = norm_of(step.evaluation.velocity);
        INFO("excess in eps: " << static_cast<double>(
                 (speed / static_cast<long double>(limit) - 1) / static_cast<long double>(eps)));
        REQUIRE(speed <= static_cast<long double>(limit) * (1 + 4 * static_cast<long double>(eps)));
        for (int i = 0; i < View::Dim; ++i) REQUIRE(std::isfinite(step.next[i]));
        if (norm_of(e.velocity) > static_cast<long double>(std::numeric_limits<Scalar>::max())) {
          // |f| itself is beyond the largest finite value: still limited to the limit, not to 0.
          REQUIRE(step.speed_limited);
          REQUIRE(speed >=
                  static_cast<long double>(limit) * (1 - 4 * static_cast<long double>(eps)));
          ++counts.limited_at_overflow;
        }
      }
      // Per-axis limits (a joint controller's): each |f_i| within its axis' limit.
      bmds::AxisRateLimits<Scalar, View::Dim> axes;
      for (int i = 0; i < View::Dim; ++i) axes.max_rate_per_s[i] = Scalar(i + 1);
      const auto axis_step = bmds::integrate_step(model, xi, Scalar(1e-3), axes);
      if (axis_step.evaluation.status != bmds::Status::kOk) {
        REQUIRE(axis_step.evaluation.velocity.isZero(Scalar(0)));
        REQUIRE(axis_step.next == xi);
        continue;
      }
      for (int i = 0; i < View::Dim; ++i) {
        INFO("axis " << i);  // the scale limit / |f_i| and the product each round: 2 eps
        REQUIRE(std::abs(axis_step.evaluation.velocity[i]) <= Scalar(i + 1) * (1 + 2 * eps));
        REQUIRE(std::isfinite(axis_step.next[i]));
      }
    }
  }
  return counts;
}

}  // namespace

TEST_CASE("a finite state far beyond the model gives kNonFiniteResult, never inf or NaN") {
  // (1e308, 1e308) and (3e38, 3e38): the fallback A^1 xi overflows.
  const auto d = chain2::evaluate(chain2::State(1e308, 1e308));
  CHECK(d.status == bmds::Status::kNonFiniteResult);
  CHECK(d.velocity.isZero(0.0));
  const auto f = chain2f::evaluate(chain2f::State(3e38f, 3e38f));
  CHECK(f.status == bmds::Status::kNonFiniteResult);
  CHECK(f.velocity.isZero(0.0f));
  // A limit does not turn it into kOk, and the step holds the state.
  const auto step = chain2::integrate_step(chain2::State(1e308, 1e308), 1e-3, 1.0);
  CHECK(step.evaluation.status == bmds::Status::kNonFiniteResult);
  CHECK(step.next == chain2::State(1e308, 1e308));
  // The streaming stepper holds its setpoint and says why.
  bmds::Stepper<chain2::View> stepper(chain2::kModel, {1000, 1.0});
  stepper.reset(chain2::State(0.5, 0.5), 0);
  const auto out = stepper.step(1000, chain2::State(1e308, 1e308));
  CHECK(out.status == bmds::StepStatus::kNonFiniteResult);
  CHECK(out.setpoint == chain2::State(0.5, 0.5));
}

TEST_CASE("a step whose next state overflows is refused") {
  // Finite velocity, finite dt, but xi + dt f beyond the largest double.
  const double max = std::numeric_limits<double>::max();
  const chain2::State xi(max, 0.0);
  const auto e = chain2::evaluate(xi);
  if (e.status == bmds::Status::kOk) {
    const auto step = chain2::integrate_step(xi, 1e300);
    CHECK(step.evaluation.status == bmds::Status::kNonFiniteResult);
    CHECK(step.next == xi);
    CHECK(step.evaluation.velocity.isZero(0.0));
  } else {
    CHECK(e.status == bmds::Status::kNonFiniteResult);
  }
  CHECK(chain2::integrate_step(chain2::State(0.3, 0.1), 1e-3, std::nan("")).evaluation.status ==
        bmds::Status::kNonFiniteState);
  // The same with per-axis limits: an overflowing step, and a NaN limit, are refused.
  bmds::AxisRateLimits<double, 2> axes;
  if (e.status == bmds::Status::kOk) {
    const auto step = bmds::integrate_step(chain2::kModel, xi, 1e300, axes);
    CHECK(step.evaluation.status == bmds::Status::kNonFiniteResult);
    CHECK(step.next == xi);
  }
  axes.max_rate_per_s[1] = std::nan("");
  const auto refused = bmds::integrate_step(chain2::kModel, chain2::State(0.3, 0.1), 1e-3, axes);
  CHECK(refused.evaluation.status == bmds::Status::kNonFiniteState);
  CHECK(refused.next == chain2::State(0.3, 0.1));
}

TEST_CASE("every state from 1 to the largest finite value: finite velocity or a refusal") {
  const Counts c2 = sweep(chain2::kModel);
  const Counts c6 = sweep(chain6::kModel);
  const Counts ce = sweep(example::kModel);
  const Counts f2 = sweep(chain2f::kModel);
  const Counts f6 = sweep(chain6f::kModel);
  const Counts fe = sweep(examplef::kModel);
  // The sweep reaches both outcomes and the overflowing-|f| limiter path in both scalars, so
  // each branch above was exercised (a sweep that never overflows would prove nothing).
  for (const Counts& c : {c2, c6, ce, f2, f6, fe}) {
    CHECK(c.ok > 0);
    CHECK(c.refused > 0);
  }
  CHECK(c2.limited_at_overflow + c6.limited_at_overflow + ce.limited_at_overflow > 0);
  CHECK(f2.limited_at_overflow + f6.limited_at_overflow + fe.limited_at_overflow > 0);
}
