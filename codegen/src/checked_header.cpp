#include "bmds/codegen/checked_header.hpp"

#include <stdexcept>

#include "bmds/model/input_error.hpp"

namespace bmds::codegen {

std::string model_name_problem(const std::string& name) {
  if (is_valid_model_name(name)) return {};
  return "'" + name + "' is not a C++ identifier that can name a namespace";
}

CheckedHeader generate_checked_header(const model::ModelFile& model, const std::string& file,
                                      const HeaderOptions& options,
                                      const model::ValidationOptions& validation) {
  CheckedHeader result;
  result.report = model::validate_model(model, file, validation);
  try {
    result.text = generate_header(model, options);
  } catch (const std::invalid_argument& e) {
    throw model::InputError(file, 0, "", e.what());
  }
  return result;
}

}  // namespace bmds::codegen
