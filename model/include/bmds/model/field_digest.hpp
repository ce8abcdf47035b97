// The identity of a model's field, which a training certificate is issued for: a certificate
// whose digest differs from the model's was issued for other numbers (the file was edited).
#pragma once

#include <string>

#include "bmds/model/model_file.hpp"

namespace bmds::model {

/// SHA-256 (hex) of the numbers that define the field: dim, delta, the target, the field block,
/// the tree and every Gaussian's mu, sigma, A, B and v, as IEEE-754 bit patterns in
/// little-endian order, so every platform gets the same digest; and where the certificate
/// states (b), certified_core_ratio(), when the report gives it. The training parameters, the
/// rest of the report and the JSON formatting do not enter it.
std::string field_digest(const ModelFile& model);

/// report.certificate.b_core_ratio: the certificate states (b) where p >= this x delta (D's
/// core; 1: everywhere in D). 0 when the report does not give a finite positive one.
double certified_core_ratio(const ModelFile& model);

}  // namespace bmds::model
