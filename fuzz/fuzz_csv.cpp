// libFuzzer target: the CSV reader (and the checks on the loaded set). Bad input must end in an
// InputError; anything else (another exception, a crash, a leak, an over-limit allocation, a
// timeout) is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "bmds/model/input_error.hpp"
#include "bmds/trainer/load_demonstrations.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  bmds::trainer::LoadOptions options;
  if (size % 2 == 1) options.dt = 0.01;  // files without a t column are read half the time
  try {
    const auto demos = bmds::trainer::parse_csv(text, "fuzz.csv", options);
    bmds::trainer::check_demonstrations(demos, options);
  } catch (const bmds::model::InputError&) {
  }
  return 0;
}
