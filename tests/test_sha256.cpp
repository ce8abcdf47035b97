// SHA-256 (trainer/sha256.hpp) against the FIPS 180-2 (Appendix B) test vectors.
#include <catch2/catch.hpp>
#include <string>

#include "bmds/model/sha256.hpp"

using bmds::model::Sha256;

TEST_CASE("sha256 matches the FIPS 180-2 one-block and multi-block vectors") {
  CHECK(Sha256::hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(Sha256::hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(Sha256::hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST_CASE("sha256 of one million 'a' (FIPS 180-2 B.3), fed in uneven pieces") {
  const std::string chunk(997, 'a');
  Sha256 hasher;
  std::size_t left = 1000000;
  while (left > 0) {
    const std::size_t take = std::min(left, chunk.size());
    hasher.update(std::string_view(chunk.data(), take));
    left -= take;
  }
  CHECK(hasher.hex_digest() == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  CHECK(Sha256::hex(std::string(1000000, 'a')) ==
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("sha256 split updates around the padding boundary give the one-shot digest") {
  for (std::size_t n : {55u, 56u, 63u, 64u, 119u, 120u}) {
    INFO("length " << n);
    const std::string text(n, 'x');
    Sha256 split;
    split.update(text.substr(0, n / 3));
    split.update(text.substr(n / 3));
    CHECK(split.hex_digest() == Sha256::hex(text));
  }
}
