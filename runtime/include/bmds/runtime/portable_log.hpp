// Portable natural logarithm for double and float: the same bits on every target, for the same
// reason as portable_exp.hpp (libm's log differs between C libraries). Only + - * /, and the
// exponent bits: x = m 2^e with m in [sqrt(2)/2, sqrt(2)), log x = e ln2 + 2 atanh(t),
// t = (m - 1) / (m + 1), |t| <= 0.172, atanh by its odd power series in Horner form.
// Accuracy: within 2 ulp for positive normal and subnormal x (tested against std::log).
// Real-time safe: yes (no heap, no exceptions, no libm, bounded time).
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace bmds {
namespace detail {

inline double log_double(double x) noexcept {
  if (!(x > 0.0))
    return x == 0.0 ? -std::numeric_limits<double>::infinity()
                    : std::numeric_limits<double>::quiet_NaN();
  if (x == std::numeric_limits<double>::infinity()) return x;
  int e = 0;
  if (x < 0x1p-1022) {  // subnormal: scale into the normal range first (exact)
    x *= 0x1p54;
    e = -54;
  }
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  e += static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  bits = (bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL;  // m in [1, 2)
  double m;
  std::memcpy(&m, &bits, sizeof m);
  if (m > 0x1.6a09e667f3bcdp+0) {  // sqrt(2): m / 2 is exact
    m *= 0.5;
    ++e;
  }
  const double t = (m - 1.0) / (m + 1.0);
  const double t2 = t * t;
  // 2 atanh(t) = 2 (t + t^3/3 + t^5/5 + ...): truncation after t^25 < 1e-19 for |t| <= 0.172.
  double p = 1.0 / 25.0;
  p = p * t2 + 1.0 / 23.0;
  p = p * t2 + 1.0 / 21.0;
  p = p * t2 + 1.0 / 19.0;
  p = p * t2 + 1.0 / 17.0;
  p = p * t2 + 1.0 / 15.0;
  p = p * t2 + 1.0 / 13.0;
  p = p * t2 + 1.0 / 11.0;
  p = p * t2 + 1.0 / 9.0;
  p = p * t2 + 1.0 / 7.0;
  p = p * t2 + 1.0 / 5.0;
  p = p * t2 + 1.0 / 3.0;
  const double log_m = 2.0 * t + 2.0 * t * t2 * p;
  constexpr double kLn2Hi = 0x1.62e42fee00000p-1;  // trailing zeros: e * kLn2Hi is exact
  constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;
  return e * kLn2Hi + (e * kLn2Lo + log_m);
}

inline float log_float(float x) noexcept {
  if (!(x > 0.0f))
    return x == 0.0f ? -std::numeric_limits<float>::infinity()
                     : std::numeric_limits<float>::quiet_NaN();
  if (x == std::numeric_limits<float>::infinity()) return x;
  int e = 0;
  if (x < 0x1p-126f) {
    x *= 0x1p24f;
    e = -24;
  }
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  e += static_cast<int>((bits >> 23) & 0xff) - 127;
  bits = (bits & 0x007fffffu) | 0x3f800000u;
  float m;
  std::memcpy(&m, &bits, sizeof m);
  if (m > 0x1.6a09e6p+0f) {
    m *= 0.5f;
    ++e;
  }
  const float t = (m - 1.0f) / (m + 1.0f);
  const float t2 = t * t;
  // Truncation after t^11 < 2e-10 for |t| <= 0.172.
  float p = 1.0f / 11.0f;
  p = p * t2 + 1.0f / 9.0f;
  p = p * t2 + 1.0f / 7.0f;
  p = p * t2 + 1.0f / 5.0f;
  p = p * t2 + 1.0f / 3.0f;
  const float log_m = 2.0f * t + 2.0f * t * t2 * p;
  constexpr float kLn2Hi = 0x1.62e400p-1f;  // exact products for |e| < 2^12
  constexpr float kLn2Lo = 0x1.7f7d1cp-20f;
  const float ef = static_cast<float>(e);
  return ef * kLn2Hi + (ef * kLn2Lo + log_m);
}

}  // namespace detail

/// log(x) with identical bits on every IEEE-754 target; log(0) = -inf, log(x < 0) = NaN.
/// Real-time safe.
template <typename Scalar>
inline Scalar portable_log(Scalar x) noexcept {
  static_assert(std::is_same_v<Scalar, double> || std::is_same_v<Scalar, float>,
                "portable_log supports double and float");
  if constexpr (std::is_same_v<Scalar, double>) {
    return detail::log_double(x);
  } else {
    return detail::log_float(x);
  }
}

}  // namespace bmds
