#include "bmds/model/field_digest.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "bmds/model/sha256.hpp"

namespace bmds::model {
namespace {

// Appends fixed-width little-endian words: the digest depends on the values, not on the host.
class Words {
 public:
  void integer(std::int64_t value) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    word(bits);
  }
  void number(double value) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    word(bits);
  }
  template <typename Matrix>
  void numbers(const Matrix& m) {
    integer(m.rows());
    integer(m.cols());
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      for (Eigen::Index c = 0; c < m.cols(); ++c) number(m(r, c));
  }
  std::string hex() { return hash_.hex_digest(); }

 private:
  void word(std::uint64_t bits) {
    char bytes[8];
    for (int i = 0; i < 8; ++i) bytes[i] = static_cast<char>((bits >> (8 * i)) & 0xffu);
    hash_.update(std::string_view(bytes, sizeof bytes));
  }
  Sha256 hash_;
};

}  // namespace

double certified_core_ratio(const ModelFile& model) {
  if (!model.report.is_object() || !model.report.contains("certificate")) return 0;
  const nlohmann::json& c = model.report["certificate"];
  if (!c.is_object() || !c.contains("b_core_ratio") || !c["b_core_ratio"].is_number()) return 0;
  const double ratio = c["b_core_ratio"].get<double>();
  return std::isfinite(ratio) && ratio > 0 ? ratio : 0;
}

std::string field_digest(const ModelFile& model) {
  Words w;
  w.integer(model.dim);
  w.number(model.delta);
  w.numbers(model.target);
  w.integer(model.field.smooth ? 1 : 0);
  w.number(model.field.band_width);
  w.number(model.field.plane_softness);
  w.number(model.field.speed_cap);
  if (model.field.lyapunov.size() > 0) {  // absent: the digest of a field without one
    w.numbers(model.field.lyapunov);
    w.number(model.field.descent_rate);
    w.number(model.field.descent_radius);
  }
  w.integer(static_cast<std::int64_t>(model.parents.size()));
  for (int parent : model.parents) w.integer(parent);
  // Where the certificate states (b) (absent: everywhere in D, the digest of older files).
  if (const double ratio = certified_core_ratio(model); ratio > 0) w.number(ratio);
  w.integer(static_cast<std::int64_t>(model.gaussians.size()));
  for (const GaussianRecord& g : model.gaussians) {
    w.numbers(g.mu);
    w.numbers(g.sigma);
    w.numbers(g.A);
    w.numbers(g.B);
    w.numbers(g.v);
  }
  return w.hex();
}

}  // namespace bmds::model
