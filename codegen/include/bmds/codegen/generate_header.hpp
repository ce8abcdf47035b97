// Emits the constexpr C++17 header of a model (docs/codegen.md): the model as immutable
// `inline constexpr` data in a namespace named after it, plus a constexpr bmds::ModelView.
#pragma once

#include <string>

#include "bmds/codegen/model_name.hpp"
#include "bmds/model/model_file.hpp"

namespace bmds::codegen {

enum class ScalarType { kDouble, kFloat };

struct HeaderOptions {
  std::string name;  ///< namespace of the model: a C++ identifier, e.g. "angle"
  ScalarType scalar = ScalarType::kDouble;
  std::string model_sha256;  ///< content hash of the model file's bytes, printed in the banner
};

/// Version of the generator printed in the banner (the project version).
std::string generator_version();

/// The header's text. Deterministic: the same model and options give the same bytes. Throws
/// std::invalid_argument for a bad name or a value that is NaN/Inf (or overflows float).
/// Does not validate the model: call validate_model() first.
std::string generate_header(const model::ModelFile& model, const HeaderOptions& options);

}  // namespace bmds::codegen
