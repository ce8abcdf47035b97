// The identity of a model's field, which a training certificate is issued for: a certificate
// whose digest differs from the model's was issued for other numbers (the file was edited).
#pragma once

#include <string>

#include "bmds/model/model_file.hpp"

namespace bmds::model {

/// SHA-256 (hex) of the numbers that define the field: dim, delta, the target, the field block,
/// the tree and every Gaussian's mu, sigma, A, B and v, as IEEE-754 bit patterns in
/// little-endian order, so every platform gets the same digest. The training parameters, the
/// report and the JSON formatting do not enter it.
std::string field_digest(const ModelFile& model);

}  // namespace bmds::model
