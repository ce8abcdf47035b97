// libFuzzer target: the model file reader and the validator that `bmds codegen` and
// `bmds verify` share; a model that passes them must generate a header (a float header may be
// refused for a value that overflows float). Bad input must end in an InputError.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "bmds/codegen/generate_header.hpp"
#include "bmds/model/input_error.hpp"
#include "bmds/model/model_file.hpp"
#include "bmds/model/validate_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  bmds::model::ModelFile model;
  try {
    model = bmds::model::parse_model_file(text, "fuzz.json");
    bmds::model::ValidationOptions options;
    options.samples_per_gaussian = 16;  // the same checks on fewer points: fast enough to fuzz
    options.require_certificate = false;
    bmds::model::validate_model(model, "fuzz.json", options);
  } catch (const bmds::model::InputError&) {
    return 0;
  }
  bmds::codegen::HeaderOptions header;
  header.name = "fuzzed";
  if (bmds::codegen::generate_header(model, header).find("namespace fuzzed {") ==
      std::string::npos) {
    std::abort();
  }
  header.scalar = bmds::codegen::ScalarType::kFloat;
  try {
    bmds::codegen::generate_header(model, header);
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).find("overflows float") == std::string::npos) std::abort();
  }
  return 0;
}
