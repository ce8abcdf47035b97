// What `bmds codegen` does between reading a model file and writing its header, as one call for
// the command-line tool and the Python module: validate, then generate; problems become
// model::InputError naming the file, with the same messages on both paths.
#pragma once

#include <string>

#include "bmds/codegen/generate_header.hpp"
#include "bmds/model/model_file.hpp"
#include "bmds/model/validate_model.hpp"

namespace bmds::codegen {

struct CheckedHeader {
  std::string text;                ///< the header
  model::ValidationReport report;  ///< the sampled checks' counts and the certificate's verdict
};

/// model::validate_model (throws InputError naming `file`), then generate_header; a value the
/// header cannot hold (NaN, a float overflow) becomes an InputError naming `file` too. A model
/// whose certificate does not hold is refused when validation.require_certificate, and the
/// message ends with `how_to_insist` (the caller's option that generates it anyway); else the
/// header is generated and report.certificate_problem says why it is uncertified.
/// `file` is used in messages only.
CheckedHeader generate_checked_header(const model::ModelFile& model, const std::string& file,
                                      const HeaderOptions& options,
                                      const model::ValidationOptions& validation,
                                      const std::string& how_to_insist);

}  // namespace bmds::codegen
