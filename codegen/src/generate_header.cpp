#include "bmds/codegen/generate_header.hpp"

#include <cctype>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "bmds/codegen/float_literal.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/runtime/model_view.hpp"

#ifndef BMDS_VERSION_STRING
#error "BMDS_VERSION_STRING must be defined by the build"
#endif

namespace bmds::codegen {
namespace {

const std::set<std::string>& cpp_keywords() {
  static const std::set<std::string> keywords = {"alignas",       "alignof",     "and",
                                                 "and_eq",        "asm",         "auto",
                                                 "bitand",        "bitor",       "bool",
                                                 "break",         "case",        "catch",
                                                 "char",          "char8_t",     "char16_t",
                                                 "char32_t",      "class",       "compl",
                                                 "concept",       "const",       "consteval",
                                                 "constexpr",     "constinit",   "const_cast",
                                                 "continue",      "co_await",    "co_return",
                                                 "co_yield",      "decltype",    "default",
                                                 "delete",        "do",          "double",
                                                 "dynamic_cast",  "else",        "enum",
                                                 "explicit",      "export",      "extern",
                                                 "false",         "float",       "for",
                                                 "friend",        "goto",        "if",
                                                 "inline",        "int",         "long",
                                                 "mutable",       "namespace",   "new",
                                                 "noexcept",      "not",         "not_eq",
                                                 "nullptr",       "operator",    "or",
                                                 "or_eq",         "private",     "protected",
                                                 "public",        "register",    "reinterpret_cast",
                                                 "requires",      "return",      "short",
                                                 "signed",        "sizeof",      "static",
                                                 "static_assert", "static_cast", "struct",
                                                 "switch",        "template",    "this",
                                                 "thread_local",  "throw",       "true",
                                                 "try",           "typedef",     "typeid",
                                                 "typename",      "union",       "unsigned",
                                                 "using",         "virtual",     "void",
                                                 "volatile",      "wchar_t",     "while",
                                                 "xor",           "xor_eq",      "std",
                                                 "bmds"};
  return keywords;
}

// Prints values with the chosen scalar: double as is, float rounded once from double.
class Emitter {
 public:
  explicit Emitter(ScalarType scalar) : scalar_(scalar) {}

  std::string literal(double value, const std::string& what) const {
    if (!std::isfinite(value)) throw std::invalid_argument(what + ": NaN or infinity");
    if (scalar_ == ScalarType::kDouble) return hex_literal(value);
    const auto rounded = static_cast<float>(value);
    if (!std::isfinite(rounded)) throw std::invalid_argument(what + ": overflows float");
    return hex_literal(rounded);
  }

  // `inline constexpr Scalar name[count] = {...};` with `per_line` literals per line and an
  // optional comment line before each group of `group` values (e.g. one per Gaussian).
  void array(std::ostringstream& out, const std::string& name, const std::string& size_expr,
             const std::vector<double>& values, std::size_t per_line, std::size_t group,
             const std::string& group_label, const std::string& doc) const {
    out << "/// " << doc << "\n";
    out << "inline constexpr Scalar " << name << "[" << size_expr << "] = {\n";
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (group > 0 && i % group == 0) {
        out << "    // " << group_label << (i / group + 1) << "\n";
      }
      const bool line_start = (group > 0 ? (i % group) % per_line : i % per_line) == 0;
      out << (line_start ? "    " : " ") << literal(values[i], name + "[" + std::to_string(i) + "]")
          << ",";
      const bool line_end =
          (group > 0 ? (i % group) % per_line == per_line - 1 || i % group == group - 1
                     : i % per_line == per_line - 1) ||
          i + 1 == values.size();
      if (line_end) out << "\n";
    }
    out << "};\n\n";
  }

  // `inline constexpr int name[count] = {...};`, one line.
  static void int_array(std::ostringstream& out, const std::string& name,
                        const std::vector<int>& values, const std::string& doc) {
    out << "/// " << doc << "\n";
    out << "inline constexpr int " << name << "[kNumGaussians] = {";
    for (std::size_t i = 0; i < values.size(); ++i) out << (i ? ", " : "") << values[i];
    out << "};\n\n";
  }

 private:
  ScalarType scalar_;
};

}  // namespace

std::string generator_version() {
  return BMDS_VERSION_STRING;
}

bool is_valid_model_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  if (!(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  // Names with a double underscore or a leading underscore + capital are reserved.
  if (name.find("__") != std::string::npos) return false;
  if (name[0] == '_') return false;
  return cpp_keywords().count(name) == 0;
}

std::string generate_header(const model::ModelFile& model, const HeaderOptions& options) {
  if (!is_valid_model_name(options.name)) {
    throw std::invalid_argument("model name '" + options.name +
                                "' is not a usable C++ namespace name (letters, digits, _; "
                                "starting with a letter; no keyword)");
  }
  const int d = model.dim;
  const int num_k = static_cast<int>(model.gaussians.size());
  const model::PackedModel packed = model::pack_model(model);
  const bool is_float = options.scalar == ScalarType::kFloat;
  const Emitter emit(options.scalar);

  std::vector<double> mu_v, sigma;
  for (const auto& g : model.gaussians) {
    for (int i = 0; i < d; ++i) mu_v.push_back(g.mu[d + i]);
    for (int r = 0; r < 2 * d; ++r) {
      for (int c = 0; c < 2 * d; ++c) sigma.push_back(g.sigma(r, c));
    }
  }
  const auto per_gaussian = [](int count) { return static_cast<std::size_t>(count); };
  const std::size_t per_line = is_float ? 5 : 4;

  std::ostringstream out;
  out << "// generated by bmds codegen " << generator_version() << ", do not edit\n";
  out << "// model sha256: " << options.model_sha256 << "\n";
  out << "// model: d = " << d << ", K = " << num_k
      << ", scalar = " << (is_float ? "float" : "double") << "\n";
  if (is_float) {
    out << "// float: every value was computed in double and rounded once to float\n";
    out << "// (round to nearest); the runtime then evaluates in float.\n";
  }
  out << "// Data layout: bmds::ModelView (runtime/include/bmds/runtime/model_view.hpp); values\n"
         "// are hexadecimal floating-point literals, exact. Positions are target-centred.\n";
  out << "#pragma once\n\n";
  out << "#include \"bmds/runtime/evaluate.hpp\"\n";
  out << "#include \"bmds/runtime/integrate.hpp\"\n";
  out << "#include \"bmds/runtime/model_view.hpp\"\n\n";
  out << "static_assert(bmds::kRuntimeFormatVersion == " << kRuntimeFormatVersion << ", \""
      << options.name
      << ": header generated for another runtime format; regenerate it with bmds codegen\");\n\n";
  out << "namespace " << options.name << " {\n\n";
  out << "using Scalar = " << (is_float ? "float" : "double") << ";\n";
  out << "inline constexpr int kDim = " << d << ";           ///< d\n";
  out << "inline constexpr int kNumGaussians = " << num_k << ";  ///< K\n";
  out << "inline constexpr const char* kModelSha256 = \"" << options.model_sha256 << "\";\n\n";
  out << "/// alpha: delta = alpha * min of p over the training points\n";
  out << "inline constexpr Scalar kAlpha = " << emit.literal(model.alpha, "alpha") << ";\n";
  out << "/// log(delta), delta the domain threshold on p (Eq. 4)\n";
  out << "inline constexpr Scalar kLogDelta = " << emit.literal(std::log(model.delta), "delta")
      << ";\n";
  out << "/// log(delta) + log(K): xi is in D iff log sum_k N_k >= this\n";
  out << "inline constexpr Scalar kLogDeltaK = " << emit.literal(packed.log_delta_k, "delta")
      << ";\n";
  const model::FieldSpec& field = model.field;
  out << "/// the field: Eq. 10 as the paper (kPaper) or blended and speed-capped (kSmooth)\n";
  out << "inline constexpr bmds::FieldForm kForm = bmds::FieldForm::"
      << (field.smooth ? "kSmooth" : "kPaper") << ";\n";
  out << "/// kSmooth: width of the band below D's edge, in log p\n";
  out << "inline constexpr Scalar kBandWidth = " << emit.literal(field.band_width, "band_width")
      << ";\n";
  out << "/// kSmooth: |f| <= this (0: no cap)\n";
  out << "inline constexpr Scalar kSpeedCap = " << emit.literal(field.speed_cap, "speed_cap")
      << ";\n\n";

  emit.array(out, "kTarget", "kDim", packed.target, per_line, 0, "",
             "xi*, the attractor, in the original coordinates");
  emit.array(out, "kMuX", "kNumGaussians * kDim", packed.mu_x, per_line, per_gaussian(d), "G^",
             "mu_x^k, position means");
  emit.array(out, "kMuV", "kNumGaussians * kDim", mu_v, per_line, per_gaussian(d), "G^",
             "mu_v^k, velocity means");
  emit.array(out, "kSigma", "kNumGaussians * 4 * kDim * kDim", sigma, per_line,
             per_gaussian(4 * d * d), "G^",
             "Sigma^k = [Sxx Sxv; Svx Svv], 2d x 2d row-major (as trained)");
  emit.array(out, "kInvChol", "kNumGaussians * kDim * kDim", packed.inv_chol, per_line,
             per_gaussian(d * d), "G^",
             "W^k = L^-1, Sxx^k = L L^T: lower-triangular inverse Cholesky factor, row-major");
  emit.array(out, "kLogNorm", "kNumGaussians", packed.log_norm, per_line, 0, "",
             "log of N's normalizer: -d/2 log(2 pi) - log det L^k");
  emit.array(out, "kA", "kNumGaussians * kDim * kDim", packed.A, per_line, per_gaussian(d * d),
             "G^", "A^k = Svx^k (Sxx^k)^-1 (Eq. 7), row-major");
  emit.array(out, "kB", "kNumGaussians * kDim", packed.B, per_line, per_gaussian(d), "G^",
             "B^k = mu_v^k - A^k mu_x^k (Eq. 7)");
  emit.array(out, "kNormal", "kNumGaussians * kDim", packed.normal, per_line, per_gaussian(d), "G^",
             "v^k, unit normal of the hyperplane Phi^k along the motion (Eq. 14)");
  emit.array(out, "kPlaneSlope", "kNumGaussians", packed.plane_slope, per_line, 0, "",
             "kSmooth: slope of each plane's blend (0: a hard plane)");
  Emitter::int_array(out, "kParent", packed.parent,
                     "the next Gaussian towards the target (0-based; -1: G^1)");
  Emitter::int_array(out, "kFirstChild", packed.first_child,
                     "the first Gaussian whose parent this is (-1: none, a start)");
  Emitter::int_array(out, "kNextSibling", packed.next_sibling,
                     "the next Gaussian with the same parent (-1: none)");

  out << "using View = bmds::ModelView<Scalar, kDim, kNumGaussians>;\n";
  out << "using State = bmds::StateVector<Scalar, kDim>;\n";
  out << "using Evaluation = bmds::Evaluation<Scalar, kDim>;\n";
  out << "using IntegrationStep = bmds::IntegrationStep<Scalar, kDim>;\n\n";
  out << "/// The model as the runtime sees it (fixed-size: no heap anywhere).\n";
  out << "inline constexpr View kModel{kDim,     kNumGaussians, kTarget,     kMuX,\n"
         "                            kInvChol, kLogNorm,      kA,          kB,\n"
         "                            kNormal,  kLogDeltaK,    kParent,     kFirstChild,\n"
         "                            kNextSibling, kForm,     kBandWidth,  kPlaneSlope,\n"
         "                            kSpeedCap};\n\n";
  out << "/// f(xi): Eq. 10, or its continuous form (bmds::evaluate). Real-time safe: yes.\n";
  out << "inline Evaluation evaluate(const State& xi) noexcept { return bmds::evaluate(kModel, "
         "xi); }\n\n";
  out << "/// xi + dt_s f(xi), |f| limited to max_speed_per_s when > 0 (bmds::integrate_step).\n";
  out << "/// Real-time safe: yes.\n";
  out << "inline IntegrationStep integrate_step(const State& xi, Scalar dt_s,\n"
         "                                      Scalar max_speed_per_s = 0) noexcept {\n"
         "  return bmds::integrate_step(kModel, xi, dt_s, max_speed_per_s);\n"
         "}\n\n";
  out << "}  // namespace " << options.name << "\n";
  return out.str();
}

}  // namespace bmds::codegen
