// libFuzzer target: the code generator's name and number handling. The input is a model name
// up to the first NUL, then doubles (8 bytes each). A name is refused with a reason or it
// generates a header that opens its namespace; every finite double (and its rounding to float)
// is printed as a literal that reads back to the same bits; NaN and Inf are refused.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "bmds/codegen/float_literal.hpp"
#include "bmds/codegen/generate_header.hpp"
#include "bmds/codegen/model_name.hpp"

namespace {

// The smallest model the generator accepts: d = 1, K = 1, f = -x.
bmds::model::ModelFile tiny_model() {
  bmds::model::ModelFile m;
  m.dim = 1;
  m.target = Eigen::VectorXd::Zero(1);
  m.delta = 1e-3;
  bmds::model::GaussianRecord g;
  g.mu = Eigen::VectorXd::Zero(2);
  g.sigma = Eigen::MatrixXd::Identity(2, 2);
  g.A = -Eigen::MatrixXd::Identity(1, 1);
  g.B = Eigen::VectorXd::Zero(1);
  g.v = Eigen::VectorXd::Ones(1);
  m.gaussians.push_back(g);
  return m;
}

void check_name(const std::string& name) {
  const auto problem = bmds::codegen::model_name_problem(name);
  if (problem) {
    if (problem->empty()) std::abort();  // a refusal says why
    return;
  }
  for (const char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) std::abort();
  }
  static const bmds::model::ModelFile model = tiny_model();
  bmds::codegen::HeaderOptions options;
  options.name = name;
  if (bmds::codegen::generate_header(model, options).find("namespace " + name + " {") ==
      std::string::npos) {
    std::abort();
  }
}

void check_number(double x) {
  if (!std::isfinite(x)) {
    try {
      bmds::codegen::hex_literal(x);
    } catch (const std::invalid_argument&) {
      return;
    }
    std::abort();  // NaN/Inf printed
  }
  const std::string text = bmds::codegen::hex_literal(x);
  const double back = std::strtod(text.c_str(), nullptr);
  if (std::memcmp(&back, &x, sizeof x) != 0) std::abort();
  const auto f = static_cast<float>(x);
  if (!std::isfinite(f)) return;
  std::string ftext = bmds::codegen::hex_literal(f);
  if (ftext.empty() || ftext.back() != 'f') std::abort();
  ftext.pop_back();
  const float fback = std::strtof(ftext.c_str(), nullptr);
  if (std::memcmp(&fback, &f, sizeof f) != 0) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const char* text = reinterpret_cast<const char*>(data);
  const std::size_t name_length = strnlen(text, size);
  check_name(std::string(text, name_length));
  for (std::size_t at = name_length + 1; at + 8 <= size; at += 8) {
    double x;
    std::memcpy(&x, data + at, sizeof x);
    check_number(x);
  }
  return 0;
}
