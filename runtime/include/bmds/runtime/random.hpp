// Seeded random numbers that are the same on every platform and standard library. The std::
// distributions are not specified by the standard, so the transforms of random bits into
// numbers are ours; the bits come from splitmix64 (below: 8 bytes of state, for the simulator
// and anything real-time) or from std::mt19937_64 (whose raw stream the standard specifies).
// Real-time safe: yes (no heap, no exceptions, no libm, bounded time).
#pragma once

#include <cstddef>
#include <cstdint>

namespace bmds {

/// splitmix64 (Steele, Lea & Flood 2014): state += golden gamma, then a bijective mix of the
/// state. A UniformRandomBitGenerator, so it can drive Random like std::mt19937_64. Nearby seeds
/// give unrelated streams, which also makes its first output a good seed for another engine.
class SplitMix64 {
 public:
  using result_type = std::uint64_t;
  explicit constexpr SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}
  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return ~result_type(0); }
  constexpr result_type operator()() noexcept {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

/// Uniform numbers from a 64-bit engine (SplitMix64 or std::mt19937_64) seeded with `seed`.
template <typename Engine>
class Random {
 public:
  explicit Random(std::uint64_t seed) noexcept : engine_(seed) {}
  /// The engine's next 64 bits.
  std::uint64_t next() noexcept { return static_cast<std::uint64_t>(engine_()); }
  /// Uniform in [0, 1): the top 53 bits.
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  /// An index in [0, n), n > 0; the modulo bias (< n / 2^64) does not matter for our uses.
  std::size_t index(std::size_t n) noexcept { return static_cast<std::size_t>(next() % n); }

 private:
  Engine engine_;
};

}  // namespace bmds
