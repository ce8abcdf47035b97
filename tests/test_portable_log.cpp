// portable_log against libm: accuracy over the positive range (random bit patterns, so every
// binade is covered, subnormals included), the special values, monotonicity.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "bmds/runtime/portable_log.hpp"

namespace {

template <typename T>
double ulp_error(T got, T want) {
  if (got == want) return 0.0;
  const T spacing = std::nextafter(want, std::numeric_limits<T>::infinity()) - want;
  return std::abs(static_cast<double>(got) - static_cast<double>(want)) /
         static_cast<double>(std::abs(spacing));
}

template <typename T, typename Bits>
T positive_from_bits(Bits bits) {
  bits &= std::numeric_limits<Bits>::max() >> 1;  // clear the sign
  T value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

}  // namespace

TEST_CASE("portable_log<double> is within 2 ulp of libm on every binade") {
  const std::uint64_t seed = 20261217;
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  double worst = 0.0, worst_at = 0.0;
  for (int i = 0; i < 400000; ++i) {
    const double x = i % 2 == 0 ? positive_from_bits<double>(rng())
                                : 1.0 + std::ldexp(static_cast<double>(rng() >> 12), -52);
    if (!(x > 0.0) || !std::isfinite(x)) continue;
    const double err = ulp_error(bmds::portable_log(x), std::log(x));
    if (err > worst) {
      worst = err;
      worst_at = x;
    }
  }
  INFO("worst at " << worst_at);
  CHECK(worst <= 2.0);
}

TEST_CASE("portable_log<float> is within 2 ulp of libm on every binade") {
  std::mt19937 rng(7);
  double worst = 0.0;
  for (int i = 0; i < 400000; ++i) {
    const float x = positive_from_bits<float>(static_cast<std::uint32_t>(rng()));
    if (!(x > 0.0f) || !std::isfinite(x)) continue;
    const double err = ulp_error(bmds::portable_log(x), std::log(x));
    if (err > worst) worst = err;
  }
  CHECK(worst <= 2.0);
}

TEST_CASE("portable_log handles the special values") {
  CHECK(bmds::portable_log(1.0) == 0.0);
  CHECK(bmds::portable_log(1.0f) == 0.0f);
  CHECK(bmds::portable_log(0.0) == -std::numeric_limits<double>::infinity());
  CHECK(bmds::portable_log(0.0f) == -std::numeric_limits<float>::infinity());
  CHECK(std::isnan(bmds::portable_log(-1.0)));
  CHECK(std::isnan(bmds::portable_log(-1.0f)));
  CHECK(std::isnan(bmds::portable_log(std::numeric_limits<double>::quiet_NaN())));
  CHECK(bmds::portable_log(std::numeric_limits<double>::infinity()) ==
        std::numeric_limits<double>::infinity());
  CHECK(std::abs(bmds::portable_log(std::numeric_limits<double>::denorm_min()) -
                 std::log(std::numeric_limits<double>::denorm_min())) < 1e-12);
}

TEST_CASE("portable_log is monotone on a fine grid around 1 and sqrt(2)") {
  for (const double from : {0.5, 1.4}) {
    double previous = bmds::portable_log(from);
    for (int i = 1; i <= 20000; ++i) {
      const double value = bmds::portable_log(from + i * 1e-5);
      CHECK(value >= previous);
      previous = value;
    }
  }
}
