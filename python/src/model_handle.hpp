// What a bmds.Model holds: the model file, its packed view for the evaluator, and the bytes its
// content hash is taken of (the file it was read from, or what save writes).
#pragma once

#include <string>

#include "bmds/model/model_file.hpp"
#include "bmds/model/packed_model.hpp"

namespace bmds::python {

struct ModelHandle {
  /// Checks the structure (model::validate_model without the sampled checks) and packs.
  ModelHandle(model::ModelFile model, std::string bytes, std::string where);
  static ModelHandle load(const std::string& path);

  model::ModelFile file;
  model::PackedModel packed;
  std::string text;    ///< the model file's bytes
  std::string origin;  ///< the file it came from (messages); "trained model" before save()
};

}  // namespace bmds::python
