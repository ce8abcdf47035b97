// What a model file says about its own stability certificate: the trainer's validation of
// Theorem 1 on fresh points and its convergence check, as recorded in the training report.
// The code generator refuses a model whose stated certificate does not hold.
#pragma once

#include <string>

#include "bmds/model/model_file.hpp"

namespace bmds::model {

struct StatedCertificate {
  bool present = false;  ///< the file carries the trainer's validation (hand-made files do not)
  bool holds = false;    ///< it states that every check passed
  std::string field;     ///< where it says otherwise, e.g. "report.validation.b.failed"
  std::string why;       ///< what it says, for messages
};

/// Today's statement: report.validation (a and e hold, no point fails (b) or (c)) and
/// report.convergence (every start converged), docs/model-format.md. The one place that reads
/// it, so that a later explicit field of the report is read here.
StatedCertificate stated_certificate(const ModelFile& model);

}  // namespace bmds::model
