// The Table I benchmark on LASA: every method on every shape under two protocols.
//   paper:      train on all demos; e_bar of Eq. 3 (both forms) on the demo points, model size,
//               parameters, verifier pass rate on a 16x16 grid over the enlarged box
//   train/test: train on demos 1-4, test on 5-7, every second sample (the LASA group's SEDS
//               evaluation); velocity RMSE (mean of norms / sqrt d), e_dot and cumulative DTW
//               distance of roll-outs from the demos' starts, on train and test; K
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bmds/evaluation/motion_model.hpp"

namespace bmds::evaluation {

/// The seam to the BM trainer (bm_trainer.hpp): learns a BM model from demos; throws a
/// std::runtime_error when training fails.
using BmTrainer = std::function<std::unique_ptr<MotionModel>(const trainer::Demonstrations&)>;

struct BenchmarkOptions {
  std::string lasa_dir;             ///< folder of LASA .mat files
  std::vector<std::string> shapes;  ///< empty: every .mat in lasa_dir
  std::string out_dir;  ///< plots/ and models/ (BM model files, paper protocol); empty: neither
  std::vector<std::string> methods = {"BM", "GMR-EM", "LWPR", "DMP"};
  BmTrainer bm_trainer;  ///< empty: no BM rows; GMR-EM then uses default_k
  int default_k = 8;     ///< GMR-EM's K when BM gives none (the paper's BM mean)
  int verify_grid = 16;
  bool verify_bm = true;  ///< also run `bmds verify`'s full check on BM's paper-protocol models
  bool plots = true;
  std::uint64_t seed = 1;
  std::string command;  ///< how the run was started, for the report's header
};

/// One method on one shape under one protocol. NaN marks a metric that does not apply.
struct BenchmarkRow {
  static constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();
  std::string protocol, shape, method;
  int size = 0, parameters = 0;
  double train_time_s = 0.0;
  double ebar = 0.0, ebar_root_of_mean = 0.0;                      // paper
  double ebar_trainer = std::numeric_limits<double>::quiet_NaN();  ///< BM: the report's e_bar
  double ebar_moving = 0.0;        ///< e_bar over the samples moving at >= 1% of the peak speed
  double verified_fraction = 0.0;  // paper
  double sea = 0.0, frechet = 0.0, dtw_per_length = 0.0;  // paper, mean over demos
  double rmse_train = 0.0, rmse_test = 0.0, edot_train = 0.0, edot_test = 0.0;  // train/test
  double dtwd_train = 0.0, dtwd_test = 0.0;                                     // train/test
  // train/test: what a robot feels (field_metrics.hpp), relative to the training demos' peaks:
  // speed over the demos' box x3 and along roll-outs, velocity jump between points 1e-4 L
  // apart, acceleration along roll-outs; NaN where the model is not a field of position (DMP).
  double max_speed = kNoValue, max_jump = kNoValue, max_rollout_speed = kNoValue;
  double max_acceleration = kNoValue;
  /// train/test: converged starts / all of a 16 x 16 grid over the box x1.5 and x3 each and
  /// 64 random starts in the box x10 (d = 2; d > 2: 256 random starts in each box)
  double verified_wide = kNoValue;
};

/// `bmds verify`'s check (16x16 and 64x64 grids and 256 random starts over the demos' box +50%,
/// default step and tolerance) of one BM model of the paper protocol.
struct BmVerification {
  std::string shape;
  bool passed = false;
  int converged = 0, total = 0, findings = 0;
  double slowest_s = 0.0;  ///< the slowest converged start
  std::string slowest_start;
  double time_s = 0.0;
};

struct BenchmarkResult {
  std::vector<BenchmarkRow> rows;
  std::vector<BmVerification> verifications;
  std::vector<std::string> notes;  ///< e.g. "Sine, paper: BM training failed: ..."
  std::string command;
  double run_time_s = 0.0;
};

BenchmarkResult run_benchmark(const BenchmarkOptions& options);

/// The whole report as Markdown (generated, nothing hand-written: per-shape tables and means,
/// the means over the shapes that every method has a row for) and a CSV with one line per row.
/// Both are driven by one list of metrics (benchmark.cpp), so a metric added there appears in
/// the CSV and in the tables that name it.
std::string benchmark_markdown(const BenchmarkResult& result);
std::string benchmark_csv(const BenchmarkResult& result);
/// One line per method and protocol: the means over shapes.
std::string benchmark_summary(const BenchmarkResult& result);

}  // namespace bmds::evaluation
