// A small seeded generator (splitmix64) whose sequence is the same on every platform and
// standard library, unlike std::uniform_real_distribution. Used for fault injection, encoder
// noise and demo variation so that traces are bit-for-bit repeatable.
#pragma once

#include <cstdint>

namespace bmds::fw {

class DeterministicRng {
 public:
  explicit DeterministicRng(std::uint64_t seed = 1) noexcept : state_(seed) {}
  /// Next 64 random bits. Real-time safe: yes.
  std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1) with 53 random bits. Real-time safe: yes.
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi). Real-time safe: yes.
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t state_;
};

}  // namespace bmds::fw
