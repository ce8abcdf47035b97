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
  model::ValidationReport report;  ///< the sampled checks' counts (warnings when violated)
};

/// Empty when `name` can be a model's namespace (is_valid_model_name), else the reason.
std::string model_name_problem(const std::string& name);

/// model::validate_model (throws InputError naming `file`), then generate_header; a value the
/// header cannot hold (NaN, a float overflow) becomes an InputError naming `file` too.
/// `file` is used in messages only.
CheckedHeader generate_checked_header(const model::ModelFile& model, const std::string& file,
                                      const HeaderOptions& options,
                                      const model::ValidationOptions& validation);

}  // namespace bmds::codegen
