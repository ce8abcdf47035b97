#include "bmds/codegen/checked_header.hpp"

#include <stdexcept>

#include "bmds/model/input_error.hpp"

namespace bmds::codegen {

CheckedHeader generate_checked_header(const model::ModelFile& model, const std::string& file,
                                      const HeaderOptions& options,
                                      const model::ValidationOptions& validation,
                                      const std::string& how_to_insist) {
  model::ValidationOptions report_only = validation;
  report_only.require_certificate = false;  // refused below, with the hint how to insist
  CheckedHeader result;
  result.report = model::validate_model(model, file, report_only);
  const model::ValidationReport& report = result.report;
  if (!report.certificate_problem.empty() && validation.require_certificate) {
    throw model::InputError(file, 0, report.certificate_field,
                            report.certificate_problem +
                                "; refused: the model's stability certificate does not hold (" +
                                how_to_insist + " generates it anyway)");
  }
  try {
    result.text = generate_header(model, options);
  } catch (const std::invalid_argument& e) {
    throw model::InputError(file, 0, "", e.what());
  }
  return result;
}

}  // namespace bmds::codegen
