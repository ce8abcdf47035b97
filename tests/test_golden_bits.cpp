// Bit patterns: SHA-256 of the evaluator's outputs (velocity bits, region, D membership) for
// the golden headers on a fixed state set, against committed hashes. The states are built from
// the model's own values plus integer multiples of powers of two (exact, no libm), so every
// IEEE-754 target evaluates the very same inputs; with the deterministic flags the hashes must
// then match everywhere (the cross-toolchain tests run this same test under QEMU).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>

#include "bmds/model/sha256.hpp"
#include "chain_d2_k8_double.hpp"
#include "chain_d2_k8_float.hpp"
#include "chain_d6_k15_double.hpp"
#include "chain_d6_k15_float.hpp"

namespace {

constexpr int kStates = 20000;

template <typename T>
void append_bits(std::string& bytes, T value) {
  using Bits = std::conditional_t<sizeof(T) == 8, std::uint64_t, std::uint32_t>;
  Bits bits;
  std::memcpy(&bits, &value, sizeof bits);
  for (std::size_t i = 0; i < sizeof bits; ++i) {
    bytes.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));  // little-endian, explicitly
  }
}

template <typename View>
std::string output_hash(const View& m, std::uint64_t seed) {
  using S = typename View::Scalar;
  constexpr int d = View::Dim;
  std::mt19937_64 rng(seed);  // specified by the standard: same sequence everywhere
  std::string bytes;
  for (int n = 0; n < kStates; ++n) {
    const auto k = static_cast<int>(rng() % View::MaxK);
    bmds::StateVector<S, d> xi;
    const int kind = static_cast<int>(rng() % 10);
    for (int i = 0; i < d; ++i) {
      const auto step = static_cast<int>(rng() % 4001) - 2000;  // exact offsets of 2^-14
      S value = m.target[i] + m.mu_x[k * d + i] + std::ldexp(static_cast<S>(step), -14);
      if (kind == 9) value = std::ldexp(static_cast<S>(step), static_cast<int>(rng() % 60));
      if (kind == 8 && n % 2 == 0) value = m.target[i];
      xi[i] = value;
    }
    const auto e = bmds::evaluate(m, xi);
    for (int i = 0; i < d; ++i) append_bits(bytes, e.velocity[i]);
    bytes.push_back(static_cast<char>(e.region));
    bytes.push_back(static_cast<char>(e.in_domain));
    const auto g = bmds::evaluate_gmr(m, xi);
    for (int i = 0; i < d; ++i) append_bits(bytes, g.velocity[i]);
  }
  return bmds::model::Sha256::hex(bytes);
}

}  // namespace

// To update after an intended change of the evaluator's arithmetic: run this test, copy the
// printed hashes, and say in the commit why the bits changed (the trainer certifies this code).
TEST_CASE("evaluator outputs hash to the committed bit patterns") {
  const std::string h2 = output_hash(chain2::kModel, 1);
  const std::string h2f = output_hash(chain2f::kModel, 2);
  const std::string h6 = output_hash(chain6::kModel, 3);
  const std::string h6f = output_hash(chain6f::kModel, 4);
  INFO("chain2 " << h2 << "\nchain2f " << h2f << "\nchain6 " << h6 << "\nchain6f " << h6f);
  CHECK(h2 == "b964ebd4a3419b79251b6b0dcea5cb46a9f31584cd883c64b9d50139fb9bb09a");
  CHECK(h2f == "63908a15dd355d7e1d89e5492c1e6a192248c6e90685d15d3df87aeb5da8e898");
  CHECK(h6 == "c77b61dedc10ec7b628d531ded3c9075eaf6537fbe9c9e40f1890ebfa0152961");
  CHECK(h6f == "3787fb5737f3db3fb8fd16bd2e6c6b4c6dd1f85b721cbf98d166674d0691b691");
}
