#include "bmds/model/certificate.hpp"

namespace bmds::model {
namespace {

using nlohmann::json;

// report[path...] or nullptr when any step is missing or not an object.
const json* at(const json& root, std::initializer_list<const char*> path) {
  const json* node = &root;
  for (const char* key : path) {
    if (!node->is_object() || !node->contains(key)) return nullptr;
    node = &(*node)[key];
  }
  return node;
}

// A number as JSON text; "?" for anything else (a report field could be any value).
std::string number_or_unknown(const json* j) {
  return j != nullptr && j->is_number() ? j->dump() : "?";
}

StatedCertificate fails(const std::string& field, const std::string& why) {
  StatedCertificate c;
  c.present = true;
  c.field = field;
  c.why = why;
  return c;
}

}  // namespace

StatedCertificate stated_certificate(const ModelFile& model) {
  const json* validation = at(model.report, {"validation"});
  if (validation == nullptr) return {};
  for (const char* condition : {"a", "e"}) {
    const json* holds = at(*validation, {condition});
    if (holds == nullptr || !holds->is_boolean() || !holds->get<bool>()) {
      return fails(std::string("report.validation.") + condition,
                   std::string("condition (") + condition + ") of Theorem 1 does not hold");
    }
  }
  for (const char* condition : {"b", "c"}) {
    const json* failed = at(*validation, {condition, "failed"});
    const json* checked = at(*validation, {condition, "checked"});
    if (failed == nullptr || !failed->is_number_integer() || failed->get<long long>() != 0) {
      return fails(std::string("report.validation.") + condition + ".failed",
                   number_or_unknown(failed) + " of " + number_or_unknown(checked) +
                       " fresh points fail condition (" + condition + ") of Theorem 1");
    }
  }
  const json* starts = at(model.report, {"convergence", "starts"});
  const json* converged = at(model.report, {"convergence", "converged"});
  if (starts == nullptr || converged == nullptr || !starts->is_number_integer() ||
      !converged->is_number_integer() || *starts != *converged) {
    return fails("report.convergence.converged",
                 "not every start converges in the trainer's check (" +
                     number_or_unknown(converged) + " of " + number_or_unknown(starts) + ")");
  }
  StatedCertificate c;
  c.present = true;
  c.holds = true;
  return c;
}

}  // namespace bmds::model
