// The stability verifier: integrates a model from grids and random starts over a box and checks
// that every start reaches the target. Independent of the trainer's own checks; for BM it runs
// the runtime's bmds::evaluate (the generated code's arithmetic) through BmModel.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bmds/evaluation/motion_model.hpp"
#include "bmds/model/model_file.hpp"

namespace bmds::evaluation {

struct Box {
  Eigen::VectorXd min, max;
  double diagonal() const { return (max - min).norm(); }
};

/// Bounding box of all demonstration positions.
Box demos_box(const trainer::Demonstrations& demos);
/// The box of a model file without its demos: `report.box_min/box_max` when present, else the
/// extent of the Gaussians' mu_x and the target.
Box model_box(const model::ModelFile& model);
/// Each side grown by fraction/2 of its length (fraction 0.5: 50% larger, same centre).
Box enlarge(const Box& box, double fraction);

/// The Euler step of `bmds verify` for a BM model: well inside the stability limit of its
/// fastest local linear model (|1 + dt lambda| < 1 needs dt < 2 / |lambda|, and
/// rho(A) <= |A|_F): min(0.05, 0.1 / max_k |A^k|_F), 0.01 without dynamics.
double default_verify_dt(const model::ModelFile& model);

struct VerifyOptions {
  Box box;  ///< starts are drawn from this (already enlarged) box
  Eigen::VectorXd target;
  double dt_s = 0.01;
  double time_limit_s = 30.0;
  double tolerance = 0.0;   ///< converged within this distance; 0: 1e-3 of the box diagonal
  int coarse_grid = 16;     ///< per axis (d = 2 only; d = 1 uses it as the count)
  int fine_grid = 64;       ///< per axis (d = 2 only); 0 skips
  int random_starts = 256;  ///< uniform in the box (d > 2: the only starts)
  std::uint64_t seed = 1;
};

/// What a failing start ran into; starts ending at the same place are merged into one finding.
struct Finding {
  enum class Kind { kSpuriousAttractor, kLimitCycle, kDiverged, kTooSlow };
  Kind kind = Kind::kTooSlow;
  Eigen::VectorXd location;  ///< attractor / cycle centre / last state
  double radius = 0.0;       ///< cycle radius (max distance of its points from the centre)
  int starts = 0;            ///< how many starts ended here
  Eigen::VectorXd example_start;
};

struct StartSet {
  std::string name;
  int total = 0;
  int converged = 0;
  double slowest_s = 0.0;  ///< longest time to converge among the converged starts
  Eigen::VectorXd slowest_start;
};

struct VerifyReport {
  std::vector<StartSet> sets;
  std::vector<Finding> findings;
  double tolerance = 0.0;
  bool passed() const;
  int total() const;
  int converged() const;
};

VerifyReport verify(const MotionModel& model, const VerifyOptions& options);

const char* to_string(Finding::Kind kind);
/// Human-readable report (several lines).
std::string format_report(const VerifyReport& report, const VerifyOptions& options);

}  // namespace bmds::evaluation
