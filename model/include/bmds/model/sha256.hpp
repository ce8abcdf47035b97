// SHA-256 (FIPS 180-4), for the input-data hash of model files and the content hash of
// generated headers.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace bmds::model {

class Sha256 {
 public:
  Sha256();
  void update(std::string_view bytes);
  /// The digest as 64 lowercase hex digits; the object must not be updated afterwards.
  std::string hex_digest();

  static std::string hex(std::string_view bytes) {
    Sha256 h;
    h.update(bytes);
    return h.hex_digest();
  }

 private:
  void compress(const unsigned char* block);

  std::array<std::uint32_t, 8> state_;
  std::array<unsigned char, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
};

}  // namespace bmds::model
