// Portable seeded randomness: std::mt19937_64's raw stream is specified by the standard, its
// distributions are not, so the transforms to uniform/normal/index are ours.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace bmds::trainer {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(mix(seed)) {}

  /// splitmix64: decorrelates nearby seeds (seed, seed + 1, ...).
  static std::uint64_t mix(std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  ///< [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Index in [0, n); the modulo bias (< n / 2^64) is irrelevant here.
  std::size_t index(std::size_t n) { return static_cast<std::size_t>(engine_() % n); }
  double normal() {  // Box-Muller
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace bmds::trainer
