#include "bmds/model/model_file.hpp"

#include <Eigen/Cholesky>
#include <climits>
#include <cmath>
#include <cstdint>

#include "bmds/model/atomic_write.hpp"
#include "bmds/model/input_error.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/model/printable.hpp"
#include "bmds/model/read_file.hpp"

namespace bmds::model {
namespace {

using nlohmann::json;

json vector_json(const Eigen::VectorXd& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

json matrix_json(const Eigen::MatrixXd& m) {
  json out = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    out.push_back(row);
  }
  return out;
}

// Reads with a JSON-path-like field name for messages.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw InputError(file_, 0, field, problem);
  }

  const json& member(const json& obj, const std::string& key, const std::string& path) const {
    if (!obj.is_object() || !obj.contains(key)) fail(path + key, "missing");
    return obj.at(key);
  }

  double number(const json& j, const std::string& field) const {
    if (!j.is_number()) fail(field, "expected a number");
    const double value = j.get<double>();
    if (!std::isfinite(value)) fail(field, "not finite");
    return value;
  }

  // An int, range-checked before it is narrowed (4294967298 is not read as 2).
  int integer(const json& j, const std::string& field) const {
    if (!j.is_number_integer()) fail(field, "expected an integer");
    if (j.is_number_unsigned()
            ? j.get<std::uint64_t>() > INT_MAX
            : j.get<std::int64_t>() < INT_MIN || j.get<std::int64_t>() > INT_MAX) {
      fail(field, "integer out of range: " + j.dump());
    }
    return static_cast<int>(j.get<std::int64_t>());
  }

  Eigen::VectorXd vector(const json& j, Eigen::Index size, const std::string& field) const {
    if (!j.is_array() || static_cast<Eigen::Index>(j.size()) != size) {
      fail(field, "expected an array of " + std::to_string(size) + " numbers");
    }
    Eigen::VectorXd out(size);
    for (Eigen::Index i = 0; i < size; ++i) {
      out[i] = number(j[static_cast<size_t>(i)], field + "[" + std::to_string(i) + "]");
    }
    return out;
  }

  Eigen::MatrixXd matrix(const json& j, Eigen::Index rows, Eigen::Index cols,
                         const std::string& field) const {
    if (!j.is_array() || static_cast<Eigen::Index>(j.size()) != rows) {
      fail(field, "expected " + std::to_string(rows) + " rows");
    }
    Eigen::MatrixXd out(rows, cols);
    for (Eigen::Index r = 0; r < rows; ++r) {
      out.row(r) = vector(j[static_cast<size_t>(r)], cols, field + "[" + std::to_string(r) + "]")
                       .transpose();
    }
    return out;
  }

 private:
  std::string file_;
};

// The optional "lyapunov" block of a smooth field: P symmetric positive definite, the rate and
// the radius positive.
void read_lyapunov(const Reader& rd, const json& j, int d, FieldSpec& f) {
  if (!f.smooth) rd.fail("field.lyapunov", "only a smooth field descends a Lyapunov function");
  f.lyapunov = rd.matrix(rd.member(j, "P", "field.lyapunov."), d, d, "field.lyapunov.P");
  if (!(f.lyapunov - f.lyapunov.transpose()).isZero(0.0))
    rd.fail("field.lyapunov.P", "must be symmetric");
  if (Eigen::LLT<Eigen::MatrixXd>(f.lyapunov).info() != Eigen::Success)
    rd.fail("field.lyapunov.P", "must be positive definite");
  f.descent_rate =
      rd.number(rd.member(j, "descent_rate", "field.lyapunov."), "field.lyapunov.descent_rate");
  f.descent_radius =
      rd.number(rd.member(j, "descent_radius", "field.lyapunov."), "field.lyapunov.descent_radius");
  if (!(f.descent_rate > 0.0)) rd.fail("field.lyapunov.descent_rate", "must be > 0");
  if (!(f.descent_radius > 0.0)) rd.fail("field.lyapunov.descent_radius", "must be > 0");
}

// Version 2's "field" block; version 1 files are the paper's field (FieldSpec's defaults).
FieldSpec read_field(const Reader& rd, const json& j, int d) {
  FieldSpec f;
  const json& form = rd.member(j, "form", "field.");
  if (!form.is_string() || (form != "paper" && form != "smooth"))
    rd.fail("field.form", "expected \"paper\" or \"smooth\"");
  f.smooth = form == "smooth";
  f.band_width = rd.number(rd.member(j, "band_width", "field."), "field.band_width");
  f.plane_softness = rd.number(rd.member(j, "plane_softness", "field."), "field.plane_softness");
  f.speed_cap = rd.number(rd.member(j, "speed_cap", "field."), "field.speed_cap");
  if (f.band_width < 0.0) rd.fail("field.band_width", "must be >= 0");
  if (f.plane_softness < 0.0) rd.fail("field.plane_softness", "must be >= 0");
  if (f.speed_cap < 0.0) rd.fail("field.speed_cap", "must be >= 0");
  if (j.contains("lyapunov")) read_lyapunov(rd, j.at("lyapunov"), d, f);
  return f;
}

// The tree: parents[0] = -1, 0 <= parents[k] < k (Gaussians numbered from the target outwards).
std::vector<int> read_parents(const Reader& rd, const json& j, size_t count) {
  if (!j.is_array() || j.size() != count)
    rd.fail("parents", "expected an array of " + std::to_string(count) + " integers");
  std::vector<int> parents;
  for (size_t k = 0; k < count; ++k) {
    const std::string at = "parents[" + std::to_string(k) + "]";
    const int up = rd.integer(j[k], at);
    const bool ok = k == 0 ? up == -1 : up >= 0 && static_cast<size_t>(up) < k;
    if (!ok) rd.fail(at, k == 0 ? "must be -1 (G^1 is the root)" : "must be within 0..k-1");
    parents.push_back(up);
  }
  return parents;
}

// Counts the values and the nesting of a document without building it: the limits are
// checked before nlohmann's DOM (several times the text's size in memory) is built.
class Census : public nlohmann::json_sax<json> {
 public:
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(); }
  bool key(string_t&) override { return true; }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t byte, const std::string&,
                   const nlohmann::detail::exception& e) override {
    problem = "not valid JSON (at byte " + std::to_string(byte) + "): " + printable(e.what(), 160);
    return false;
  }

  std::string problem;  ///< empty when the document is valid and within the limits

 private:
  bool value() {
    if (++values_ <= kMaxModelValues) return true;
    problem = "more than " + std::to_string(kMaxModelValues) + " JSON values (the limit)";
    return false;
  }
  bool open() {
    if (++depth_ > kMaxModelDepth) {
      problem = "nested deeper than " + std::to_string(kMaxModelDepth) + " (the limit)";
      return false;
    }
    return value();
  }
  bool close() {
    --depth_;
    return true;
  }

  long values_ = 0;
  int depth_ = 0;
};

}  // namespace

std::string model_file_text(const ModelFile& model) {
  json gaussians = json::array();
  for (const GaussianRecord& g : model.gaussians) {
    gaussians.push_back({{"mu", vector_json(g.mu)},
                         {"sigma", matrix_json(g.sigma)},
                         {"A", matrix_json(g.A)},
                         {"B", vector_json(g.B)},
                         {"v", vector_json(g.v)},
                         {"samples", json::array({g.first_sample, g.last_sample})}});
  }
  const FieldSpec& f = model.field;
  json field = {{"form", f.smooth ? "smooth" : "paper"},
                {"band_width", f.band_width},
                {"plane_softness", f.plane_softness},
                {"speed_cap", f.speed_cap}};
  if (f.lyapunov.size() > 0) {
    field["lyapunov"] = {{"P", matrix_json(f.lyapunov)},
                         {"descent_rate", f.descent_rate},
                         {"descent_radius", f.descent_radius}};
  }
  json doc = {{"format", kModelFormat},
              {"version", kModelFormatVersion},
              {"dim", model.dim},
              {"target", vector_json(model.target)},
              {"alpha", model.alpha},
              {"delta", model.delta},
              {"field", field},
              {"gaussians", gaussians},
              {"parameters", model.parameters},
              {"report", model.report},
              {"input", model.input}};
  if (!model.parents.empty()) doc["parents"] = model.parents;
  return doc.dump(1) + "\n";
}

void write_model_file(const std::string& path, const ModelFile& model) {
  write_file_atomically(path, model_file_text(model));
}

ModelFile read_model_file(const std::string& path) {
  return parse_model_file(read_file(path, kMaxModelFileBytes), path);
}

ModelFile parse_model_file(std::string_view text, const std::string& name) {
  Reader rd(name);
  json doc;
  try {  // nlohmann reports some problems (a number beyond double) by exception, not callback
    Census census;
    if (!json::sax_parse(text, &census) || !census.problem.empty()) {
      rd.fail("", census.problem.empty() ? "not valid JSON" : census.problem);
    }
    doc = json::parse(text);
  } catch (const json::exception& e) {
    rd.fail("", "not valid JSON: " + printable(e.what(), 160));
  }
  const json& format = rd.member(doc, "format", "");
  if (!format.is_string() || format.get<std::string>() != kModelFormat) {
    rd.fail("format", std::string("expected \"") + kModelFormat + "\"");
  }
  ModelFile model;
  model.version = rd.integer(rd.member(doc, "version", ""), "version");
  if (model.version < 1 || model.version > kModelFormatVersion) {
    rd.fail("version", "unsupported version " + std::to_string(model.version) +
                           " (this build reads 1 to " + std::to_string(kModelFormatVersion) + ")");
  }
  model.dim = rd.integer(rd.member(doc, "dim", ""), "dim");
  if (model.dim < 1 || model.dim > 12) rd.fail("dim", "must be between 1 and 12");
  const int d = model.dim;
  model.target = rd.vector(rd.member(doc, "target", ""), d, "target");
  model.alpha = rd.number(rd.member(doc, "alpha", ""), "alpha");
  model.delta = rd.number(rd.member(doc, "delta", ""), "delta");
  if (!(model.delta > 0.0)) rd.fail("delta", "must be positive");
  const json& gaussians = rd.member(doc, "gaussians", "");
  if (!gaussians.is_array() || gaussians.empty())
    rd.fail("gaussians", "expected a non-empty array");
  if (gaussians.size() > static_cast<std::size_t>(kPackedMaxK)) {
    rd.fail("gaussians", std::to_string(gaussians.size()) + " Gaussians, above the limit of " +
                             std::to_string(kPackedMaxK));
  }
  for (size_t k = 0; k < gaussians.size(); ++k) {
    const std::string at = "gaussians[" + std::to_string(k) + "].";
    const json& g = gaussians[k];
    GaussianRecord rec;
    rec.mu = rd.vector(rd.member(g, "mu", at), 2 * d, at + "mu");
    rec.sigma = rd.matrix(rd.member(g, "sigma", at), 2 * d, 2 * d, at + "sigma");
    rec.A = rd.matrix(rd.member(g, "A", at), d, d, at + "A");
    rec.B = rd.vector(rd.member(g, "B", at), d, at + "B");
    rec.v = rd.vector(rd.member(g, "v", at), d, at + "v");
    if (g.is_object() && g.contains("samples")) {
      const json& s = g.at("samples");
      if (!s.is_array() || s.size() != 2) rd.fail(at + "samples", "expected 2 integers");
      rec.first_sample = rd.integer(s[0], at + "samples[0]");
      rec.last_sample = rd.integer(s[1], at + "samples[1]");
    }
    model.gaussians.push_back(std::move(rec));
  }
  if (model.version >= 2) model.field = read_field(rd, rd.member(doc, "field", ""), d);
  if (doc.contains("parents"))
    model.parents = read_parents(rd, doc.at("parents"), gaussians.size());
  if (doc.contains("parameters")) model.parameters = doc.at("parameters");
  if (doc.contains("report")) model.report = doc.at("report");
  if (doc.contains("input")) model.input = doc.at("input");
  return model;
}

}  // namespace bmds::model
