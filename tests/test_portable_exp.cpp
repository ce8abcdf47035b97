#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "bmds/runtime/portable_exp.hpp"

namespace {

template <typename T>
double ulp_error(T got, T want) {
  if (got == want) return 0.0;
  const T spacing = std::nextafter(want, std::numeric_limits<T>::infinity()) - want;
  return std::abs(static_cast<double>(got) - static_cast<double>(want)) /
         static_cast<double>(spacing);
}

}  // namespace

TEST_CASE("portable_exp<double> is within 2 ulp of libm over the whole range") {
  const std::uint64_t seed = 20261212;
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> wide(-740.0, 709.0);
  std::uniform_real_distribution<double> narrow(-2.0, 2.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = (i % 2 == 0) ? wide(rng) : narrow(rng);
    const double want = std::exp(x);
    if (want < std::numeric_limits<double>::min()) continue;  // subnormals checked below
    const double err = ulp_error(bmds::portable_exp(x), want);
    if (err > worst) worst = err;
  }
  CHECK(worst <= 2.0);
}

TEST_CASE("portable_exp<float> is within 2 ulp of libm over the whole range") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> wide(-87.0f, 88.0f);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const float x = wide(rng);
    const double err = ulp_error(bmds::portable_exp(x), std::exp(x));
    if (err > worst) worst = err;
  }
  CHECK(worst <= 2.0);
}

TEST_CASE("portable_exp handles the special values") {
  CHECK(bmds::portable_exp(0.0) == 1.0);
  CHECK(bmds::portable_exp(0.0f) == 1.0f);
  CHECK(bmds::portable_exp(-1000.0) == 0.0);
  CHECK(bmds::portable_exp(1000.0) == std::numeric_limits<double>::infinity());
  CHECK(bmds::portable_exp(-std::numeric_limits<double>::infinity()) == 0.0);
  CHECK(std::isnan(bmds::portable_exp(std::numeric_limits<double>::quiet_NaN())));
  CHECK(std::isnan(bmds::portable_exp(std::numeric_limits<float>::quiet_NaN())));
  // Subnormal results stay close to libm (relative to the smallest normal).
  const double sub = bmds::portable_exp(-740.0);
  CHECK(sub > 0.0);
  CHECK(std::abs(sub - std::exp(-740.0)) <= 4.0 * std::numeric_limits<double>::denorm_min());
}

TEST_CASE("portable_exp is monotone on a fine grid around 0") {
  double previous = bmds::portable_exp(-1.0);
  for (int i = 1; i <= 20000; ++i) {
    const double value = bmds::portable_exp(-1.0 + i * 1e-4);
    CHECK(value >= previous);
    previous = value;
  }
}
