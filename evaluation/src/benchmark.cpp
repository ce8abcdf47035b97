#include "bmds/evaluation/benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "bmds/evaluation/bm_model.hpp"
#include "bmds/evaluation/dmp.hpp"
#include "bmds/evaluation/field_metrics.hpp"
#include "bmds/evaluation/gmr_em.hpp"
#include "bmds/evaluation/lasa.hpp"
#include "bmds/evaluation/lwpr.hpp"
#include "bmds/evaluation/metrics.hpp"
#include "bmds/evaluation/plots.hpp"
#include "bmds/evaluation/verifier.hpp"
#include "bmds/model/input_error.hpp"

namespace bmds::evaluation {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct Fitted {
  std::string method;
  std::unique_ptr<MotionModel> model;
  double time_s = 0.0;
};

Eigen::VectorXd mean_end_point(const trainer::Demonstrations& demos) {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(demos[0].pos.rows());
  for (const auto& demo : demos) sum += demo.pos.col(demo.pos.cols() - 1);
  return sum / static_cast<double>(demos.size());
}

bool wanted(const BenchmarkOptions& o, const std::string& method) {
  for (const auto& m : o.methods) {
    if (m == method) return true;
  }
  return false;
}

// BM's model file (OUT/folder/shape.json), for `bmds verify` and `bmds codegen`.
void write_bm_model(const std::vector<Fitted>& fitted, const BenchmarkOptions& o,
                    const std::string& folder, const std::string& shape) {
  if (o.out_dir.empty()) return;
  for (const Fitted& f : fitted) {
    if (const auto* bm = dynamic_cast<const BmModel*>(f.model.get())) {
      const auto dir = std::filesystem::path(o.out_dir) / folder;
      std::filesystem::create_directories(dir);
      model::write_model_file((dir / (shape + ".json")).string(), bm->file());
    }
  }
}

// Fits in dependency order: BM gives GMR-EM its K, LWPR gives DMP its number of basis functions
// (as the paper did). Returned in table order.
std::vector<Fitted> fit_all(const trainer::Demonstrations& train, const BenchmarkOptions& o,
                            const std::string& where, std::vector<std::string>& notes) {
  const Eigen::VectorXd target = mean_end_point(train);
  std::vector<Fitted> out;
  int k = o.default_k;
  if (wanted(o, "BM") && o.bm_trainer) {
    const auto start = Clock::now();
    try {
      auto model = o.bm_trainer(train);
      k = model->size();
      out.push_back({"BM", std::move(model), seconds_since(start)});
    } catch (const std::runtime_error& e) {  // trainer::TrainingError: recorded, not fatal
      notes.push_back(where + ": BM training failed (no BM row; GMR-EM uses K = " +
                      std::to_string(k) + "): " + e.what());
    }
  }
  if (wanted(o, "GMR-EM")) {
    const auto start = Clock::now();
    GmrEmOptions g;
    g.num_gaussians = k;
    g.seed = o.seed;
    auto model = std::make_unique<GmrEm>(train, target, g);
    out.push_back({"GMR-EM", std::move(model), seconds_since(start)});
  }
  int basis = 0;
  if (wanted(o, "LWPR") || wanted(o, "DMP")) {
    const auto start = Clock::now();
    LwprOptions l;
    l.seed = o.seed;
    auto model = std::make_unique<Lwpr>(train, l);
    basis = model->size();
    if (wanted(o, "LWPR")) out.push_back({"LWPR", std::move(model), seconds_since(start)});
  }
  if (wanted(o, "DMP")) {
    const auto start = Clock::now();
    DmpOptions dmp;
    dmp.num_basis = std::max(2, basis);
    auto model = std::make_unique<Dmp>(train, target, dmp);
    out.push_back({"DMP", std::move(model), seconds_since(start)});
  }
  return out;
}

Eigen::MatrixXd concat_vel(const trainer::Demonstrations& demos) {
  Eigen::Index total = 0;
  for (const auto& d : demos) total += d.vel.cols();
  Eigen::MatrixXd out(demos[0].vel.rows(), total);
  Eigen::Index at = 0;
  for (const auto& d : demos) {
    out.middleCols(at, d.vel.cols()) = d.vel;
    at += d.vel.cols();
  }
  return out;
}

Eigen::MatrixXd concat_pred(const MotionModel& m, const trainer::Demonstrations& demos) {
  Eigen::Index total = 0;
  for (const auto& d : demos) total += d.vel.cols();
  Eigen::MatrixXd out(demos[0].vel.rows(), total);
  Eigen::Index at = 0;
  for (const auto& d : demos) {
    out.middleCols(at, d.vel.cols()) = m.predict_along(d);
    at += d.vel.cols();
  }
  return out;
}

// The roll-out from a demo's start at the demo's sample period, until it converges or 3x the
// demo's duration has passed.
Trajectory reproduce(const MotionModel& m, const trainer::Demonstration& demo,
                     const Eigen::VectorXd& target, double tolerance) {
  RolloutOptions ro;
  ro.target = target;
  ro.dt_s = demo.time[1] - demo.time[0];
  ro.time_limit_s = 3.0 * (demo.time[demo.time.size() - 1] - demo.time[0]);
  ro.tolerance = tolerance;
  ro.divergence_radius = 1e6;
  return m.rollout(demo.pos.col(0), ro);
}

struct PathMetrics {
  double dtw = 0.0, dtw_per_length = 0.0, sea = 0.0, frechet = 0.0;
};

PathMetrics path_metrics(const MotionModel& m, const trainer::Demonstrations& demos,
                         const Eigen::VectorXd& target, double tolerance, bool all) {
  PathMetrics sum;
  for (const auto& demo : demos) {
    const Trajectory path = reproduce(m, demo, target, tolerance);
    const DtwResult dtw = dtw_distance(demo.pos, path.pos);
    sum.dtw += dtw.cumulative;
    sum.dtw_per_length += dtw.per_length();
    if (!all) continue;
    // Time-aligned: the roll-out's first S samples, held at its end when it stopped earlier.
    const Eigen::Index s = demo.pos.cols();
    Eigen::MatrixXd aligned(demo.pos.rows(), s);
    for (Eigen::Index t = 0; t < s; ++t)
      aligned.col(t) = path.pos.col(std::min(t, path.pos.cols() - 1));
    if (demo.pos.rows() == 2) sum.sea += swept_error_area(demo.pos, aligned);
    sum.frechet += frechet_distance(demo.pos, path.pos);
  }
  const double n = static_cast<double>(demos.size());
  return {sum.dtw / n, sum.dtw_per_length / n, all ? sum.sea / n : kNaN,
          all ? sum.frechet / n : kNaN};
}

// What `bmds verify MODEL --lasa-shape SHAPE` reports, with its defaults.
BmVerification verify_like_cli(const BmModel& bm, const std::string& shape,
                               const trainer::Demonstrations& demos) {
  const auto start = Clock::now();
  VerifyOptions vo;
  vo.box = enlarge(demos_box(demos), 0.5);
  vo.target = bm.file().target;
  vo.dt_s = default_verify_dt(bm.file());
  vo.time_limit_s = 60.0;
  const VerifyReport report = verify(bm, vo);
  BmVerification v;
  v.shape = shape;
  v.passed = report.passed();
  v.converged = report.converged();
  v.total = report.total();
  v.findings = static_cast<int>(report.findings.size());
  for (const StartSet& set : report.sets) {
    if (set.converged > 0 && set.slowest_s >= v.slowest_s) {
      v.slowest_s = set.slowest_s;
      std::ostringstream where;
      where << "(";
      for (Eigen::Index i = 0; i < set.slowest_start.size(); ++i)
        where << (i > 0 ? ", " : "") << set.slowest_start[i];
      where << ") in the " << set.name;
      v.slowest_start = where.str();
    }
  }
  v.time_s = seconds_since(start);
  return v;
}

// Converged / all starts from a grid over the box x1.5 and x3 and random starts out to x10.
double verified_wide(const MotionModel& m, const Box& box, const Eigen::VectorXd& target,
                     int grid) {
  int converged = 0, total = 0;
  for (const double growth : {0.5, 2.0, 9.0}) {
    VerifyOptions vo;
    vo.box = enlarge(box, growth);
    vo.target = target;
    vo.coarse_grid = growth < 9.0 ? grid : 0;
    vo.fine_grid = 0;
    vo.random_starts = growth < 9.0 ? (box.min.size() == 2 ? 0 : grid * grid) : 64;
    vo.time_limit_s = 60.0;
    const VerifyReport r = verify(m, vo);
    converged += r.converged();
    total += r.total();
  }
  return static_cast<double>(converged) / total;
}

void measure_feel(const MotionModel& m, const trainer::Demonstrations& train, const Box& box,
                  const Eigen::VectorXd& target, BenchmarkRow& row) {
  const FieldMetrics fm = measure_robot_feel(m, train, box, target);
  row.max_speed = fm.max_speed;
  row.max_jump = fm.max_jump;
  row.max_rollout_speed = fm.max_rollout_speed;
  row.max_acceleration = fm.max_acceleration;
}

trainer::Demonstrations slice(const trainer::Demonstrations& demos, size_t from, size_t to) {
  return trainer::Demonstrations(demos.begin() + static_cast<long>(from),
                                 demos.begin() + static_cast<long>(std::min(to, demos.size())));
}

}  // namespace

BenchmarkResult run_benchmark(const BenchmarkOptions& o) {
  const auto start = Clock::now();
  BenchmarkResult result;
  std::vector<std::string> shapes = o.shapes.empty() ? list_lasa_shapes(o.lasa_dir) : o.shapes;
  if (shapes.empty()) throw std::runtime_error(o.lasa_dir + ": no .mat files");
  for (const std::string& shape : shapes) {  // before any work: a typo must not cost a run
    const auto path = std::filesystem::path(o.lasa_dir) / (shape + ".mat");
    if (!std::filesystem::is_regular_file(path)) {
      throw model::InputError(path.string(), 0, "--shapes", "LASA shape not found");
    }
  }
  std::vector<std::string> plotted;
  for (const std::string& shape : shapes) {
    const auto shape_start = Clock::now();
    const trainer::Demonstrations demos =
        read_lasa_mat((std::filesystem::path(o.lasa_dir) / (shape + ".mat")).string());
    if (demos.size() < 2) throw std::runtime_error(shape + ": needs at least 2 demonstrations");
    const Box box = demos_box(demos);
    const double tolerance = 1e-3 * box.diagonal();

    // Paper protocol: all demos.
    {
      std::vector<Fitted> fitted = fit_all(demos, o, shape + ", paper", result.notes);
      write_bm_model(fitted, o, "models", shape);
      const Eigen::VectorXd target = mean_end_point(demos);
      const Eigen::MatrixXd vel = concat_vel(demos);
      for (const Fitted& f : fitted) {
        BenchmarkRow row;
        row.protocol = "paper";
        row.shape = shape;
        row.method = f.method;
        row.size = f.model->size();
        row.parameters = f.model->num_parameters();
        row.train_time_s = f.time_s;
        const Eigen::MatrixXd pred = concat_pred(*f.model, demos);
        row.ebar = ebar_mean_of_roots(vel, pred);
        row.ebar_root_of_mean = ebar_root_of_mean(vel, pred);
        EbarWeights moving;
        moving.min_speed = 0.01 * vel.colwise().norm().maxCoeff();
        row.ebar_moving = ebar_mean_of_roots(vel, pred, moving);
        if (const auto* bm = dynamic_cast<const BmModel*>(f.model.get())) {
          const auto& report = bm->file().report;  // the trainer's e_bar on its aligned samples
          if (report.contains("e_bar") && report.at("e_bar").is_number()) {
            row.ebar_trainer = report.at("e_bar").get<double>();
          }
        }
        const PathMetrics pm = path_metrics(*f.model, subsample(demos, 2), target, tolerance, true);
        row.sea = pm.sea;
        row.frechet = pm.frechet;
        row.dtw_per_length = pm.dtw_per_length;
        VerifyOptions vo;
        vo.box = enlarge(box, 0.5);
        vo.target = target;
        vo.dt_s = 0.01;
        vo.time_limit_s = 30.0;
        vo.coarse_grid = o.verify_grid;
        vo.fine_grid = 0;
        vo.random_starts = 0;
        const VerifyReport vr = verify(*f.model, vo);
        row.verified_fraction = static_cast<double>(vr.converged()) / vr.total();
        row.rmse_train = row.rmse_test = row.edot_train = row.edot_test = kNaN;
        row.dtwd_train = row.dtwd_test = kNaN;
        result.rows.push_back(row);
      }
      for (const Fitted& f : fitted) {
        const auto* bm = dynamic_cast<const BmModel*>(f.model.get());
        if (bm != nullptr && o.verify_bm)
          result.verifications.push_back(verify_like_cli(*bm, shape, demos));
      }
      if (o.plots && demos[0].pos.rows() == 2 && !o.out_dir.empty()) {
        ShapePlot plot;
        plot.shape = shape;
        plot.demos = demos;
        plot.target = target;
        plot.box = enlarge(box, 0.5);
        plot.seed = o.seed;
        for (const Fitted& f : fitted) plot.models.push_back(f.model.get());
        try {
          plot_shape((std::filesystem::path(o.out_dir) / "plots").string(), plot);
          plotted.push_back(shape);
        } catch (const std::runtime_error& e) {  // a missing figure must not lose the tables
          result.notes.push_back(shape + ": plot failed: " + e.what());
        }
      }
    }

    // Train/test protocol: demos 1-4 train, 5-7 test, every second sample.
    {
      const size_t n_train = std::min<size_t>(4, demos.size() - 1);
      const trainer::Demonstrations train = subsample(slice(demos, 0, n_train), 2);
      const trainer::Demonstrations test = subsample(slice(demos, n_train, 7), 2);
      const Eigen::VectorXd target = mean_end_point(train);
      const Box train_box = demos_box(train);
      std::vector<Fitted> fitted = fit_all(train, o, shape + ", train/test", result.notes);
      write_bm_model(fitted, o, "models/train-test", shape);
      for (const Fitted& f : fitted) {
        BenchmarkRow row;
        row.protocol = "train/test";
        row.shape = shape;
        row.method = f.method;
        row.size = f.model->size();
        row.parameters = f.model->num_parameters();
        row.train_time_s = f.time_s;
        row.ebar = row.ebar_root_of_mean = row.ebar_moving = row.verified_fraction = kNaN;
        row.sea = row.frechet = row.dtw_per_length = kNaN;
        const Eigen::MatrixXd train_vel = concat_vel(train), test_vel = concat_vel(test);
        const Eigen::MatrixXd train_pred = concat_pred(*f.model, train);
        const Eigen::MatrixXd test_pred = concat_pred(*f.model, test);
        row.rmse_train = velocity_rmse_lasa(train_vel, train_pred);
        row.rmse_test = velocity_rmse_lasa(test_vel, test_pred);
        row.edot_train = cosine_error(train_vel, train_pred);
        row.edot_test = cosine_error(test_vel, test_pred);
        row.dtwd_train = path_metrics(*f.model, train, target, tolerance, false).dtw;
        row.dtwd_test = path_metrics(*f.model, test, target, tolerance, false).dtw;
        measure_feel(*f.model, train, train_box, target, row);
        row.verified_wide = verified_wide(*f.model, train_box, target, o.verify_grid);
        result.rows.push_back(row);
      }
    }
    std::cerr << "benchmark: " << shape << " done in " << std::fixed << std::setprecision(1)
              << seconds_since(shape_start) << " s\n";
  }
  // The overview shows the first method asked for (BM by default), with empty cells where it
  // has no model.
  if (o.plots && !plotted.empty() && !o.methods.empty()) {
    try {
      plot_overview((std::filesystem::path(o.out_dir) / "plots").string(), plotted, o.methods[0]);
    } catch (const std::runtime_error& e) {
      result.notes.push_back(std::string("overview plot failed: ") + e.what());
    }
  }
  result.command = o.command;
  result.run_time_s = seconds_since(start);
  return result;
}

}  // namespace bmds::evaluation
