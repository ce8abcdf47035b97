// A fingerprint of what a controller computed: FNV-1a, 64 bit, over the IEEE-754 bit patterns
// of its outputs. A tiny, fully specified hash, so that every target (x86-64, AArch64,
// Cortex-M) can print one without a crypto library: equal fingerprints on the PC and on the
// board mean the board computed the very same bits. Header-only, C++17, no heap, no exceptions.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

namespace bmds {

class Fnv1a64 {
 public:
  /// Real-time safe: yes.
  void add_byte(std::uint8_t byte) noexcept {
    state_ ^= byte;
    state_ *= 0x100000001b3ULL;  // the FNV 64-bit prime
  }

  /// Adds the IEEE-754 bit pattern of a float or double, least significant byte first: the
  /// integer's value is the same on every target, so the hash does not depend on byte order.
  /// Real-time safe: yes.
  template <typename Scalar>
  void add_bits(Scalar value) noexcept {
    static_assert(sizeof(Scalar) == 4 || sizeof(Scalar) == 8, "float or double");
    using Bits = typename std::conditional<sizeof(Scalar) == 8, std::uint64_t, std::uint32_t>::type;
    Bits bits;
    std::memcpy(&bits, &value, sizeof bits);
    for (unsigned i = 0; i < sizeof bits; ++i) add_byte(static_cast<std::uint8_t>(bits >> (8 * i)));
  }

  /// Real-time safe: yes.
  std::uint64_t value() const noexcept { return state_; }

 private:
  std::uint64_t state_ = 0xcbf29ce484222325ULL;  // the FNV 64-bit offset basis
};

}  // namespace bmds
