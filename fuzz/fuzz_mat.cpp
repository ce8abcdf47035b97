// libFuzzer target: the .mat reader (MAT 5 parser, zlib, the demos it maps). Bad input must
// end in an InputError; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "bmds/model/input_error.hpp"
#include "bmds/trainer/load_demonstrations.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const auto demos = bmds::trainer::parse_mat(bytes, "fuzz.mat");
    bmds::trainer::check_demonstrations(demos, bmds::trainer::LoadOptions{});
  } catch (const bmds::model::InputError&) {
  }
  return 0;
}
