// The versioned model file between trainer and code generator ("bmds-model", docs/model-format.md).
// An explicit schema, not the trainer's internals: readers depend on these fields only.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace bmds::model {

inline constexpr const char* kModelFormat = "bmds-model";
inline constexpr int kModelFormatVersion = 2;

/// How the runtime turns the Gaussians into a field (runtime/model_view.hpp, FieldForm).
/// Version-1 files have no such block: they are the paper's field.
struct FieldSpec {
  bool smooth = false;          ///< false: Eq. 10 as the paper (FieldForm::kPaper)
  double band_width = 0.0;      ///< w: the band below D's edge, in log p (smooth only)
  double plane_softness = 0.0;  ///< the plane blend rises over 2 x this many stds of Sxx^k
                                ///< along v^k past Phi^k; 0: hard
  double speed_cap = 0.0;       ///< |f| <= this, in state units per second; 0: no cap
  /// P of V = xi^T P xi (d x d, symmetric positive definite) that the smooth field is made to
  /// descend everywhere (runtime: descend_lyapunov); empty: none.
  Eigen::MatrixXd lyapunov;
  double descent_rate = 0.0;    ///< the least descent speed along -P xi / |P xi| [units / s]
  double descent_radius = 0.0;  ///< within sqrt(V) < this the least speed ramps down to 0
};

/// Limits of the reader, checked before the document is built (docs/model-format.md): the
/// file's bytes, its JSON values (numbers, strings, arrays, ... each counts one) and nesting.
/// A model of K = 2048 Gaussians in d = 12 holds ~1.6 million values.
inline constexpr std::size_t kMaxModelFileBytes = std::size_t{64} << 20;
inline constexpr long kMaxModelValues = 1L << 21;
inline constexpr int kMaxModelDepth = 64;

/// One Gaussian G^k of the final mixture, in target-centred coordinates.
struct GaussianRecord {
  Eigen::VectorXd mu;     ///< 2d: mu_x then mu_v
  Eigen::MatrixXd sigma;  ///< 2d x 2d: [Sxx Sxv; Svx Svv]
  Eigen::MatrixXd A;      ///< d x d, A^k = Svx (Sxx)^-1 (Eq. 7)
  Eigen::VectorXd B;      ///< d, B^k = mu_v - A^k mu_x (Eq. 7)
  Eigen::VectorXd v;      ///< d, unit normal of the hyperplane Phi^k (points along the motion)
  int first_sample = 0;   ///< aligned sample range it was fitted on (1 = target end), inclusive
  int last_sample = 0;
};

struct ModelFile {
  int version = kModelFormatVersion;
  int dim = 0;
  Eigen::VectorXd target;                 ///< xi*, original coordinates
  double alpha = 0.5;                     ///< delta = alpha * min of p over the training points
  double delta = 0.0;                     ///< the domain threshold on p (Eq. 4): D = {p >= delta}
  std::vector<GaussianRecord> gaussians;  ///< G^1 (target) first; a chain: ... G^K (start)
  /// parents[k]: index of the next Gaussian towards the target (-1 for G^1). Empty: one chain,
  /// parents[k] = k - 1, which is what every single-pattern model is.
  std::vector<int> parents;
  FieldSpec field;
  nlohmann::json parameters = nlohmann::json::object();  ///< training parameters
  nlohmann::json report = nlohmann::json::object();      ///< training report
  nlohmann::json input = nlohmann::json::object();       ///< input files and their sha256
};

/// The file's bytes: JSON whose numbers round-trip exactly (what write_model_file writes).
std::string model_file_text(const ModelFile& model);

/// Writes model_file_text atomically (temp file + rename).
void write_model_file(const std::string& path, const ModelFile& model);

/// Reads and validates the structure (format, version, shapes, finiteness, integer ranges,
/// the limits above); throws InputError naming the file and the JSON path of the offending
/// field.
ModelFile read_model_file(const std::string& path);
/// The same from a file's text; `name` is used in messages.
ModelFile parse_model_file(std::string_view text, const std::string& name);

}  // namespace bmds::model
