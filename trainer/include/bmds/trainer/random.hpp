// The trainer's seeded randomness: the runtime's Random (runtime/random.hpp) over
// std::mt19937_64, seeded through splitmix64 so that nearby seeds give unrelated streams, plus
// standard normal deviates. Its streams decide the check sets and the merge orders of the
// restarts, so they are part of every trained model.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "bmds/runtime/random.hpp"

namespace bmds::trainer {

class Random : public bmds::Random<std::mt19937_64> {
 public:
  explicit Random(std::uint64_t seed) : bmds::Random<std::mt19937_64>(mix(seed)) {}

  /// The first splitmix64 output from state `seed`: a seed for another stream.
  static std::uint64_t mix(std::uint64_t seed) { return SplitMix64(seed)(); }

  /// Standard normal (Box-Muller; libm's log and cos, so offline only).
  double normal() {
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
};

}  // namespace bmds::trainer
