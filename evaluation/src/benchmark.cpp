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
      if (!o.out_dir.empty()) {  // BM's model files, for `bmds verify` and `bmds codegen`
        for (const Fitted& f : fitted) {
          if (const auto* bm = dynamic_cast<const BmModel*>(f.model.get())) {
            const auto models = std::filesystem::path(o.out_dir) / "models";
            std::filesystem::create_directories(models);
            model::write_model_file((models / (shape + ".json")).string(), bm->file());
          }
        }
      }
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
      std::vector<Fitted> fitted = fit_all(train, o, shape + ", train/test", result.notes);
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
  result.run_time_s = seconds_since(start);
  return result;
}

namespace {

std::string fmt(double v, int precision = 4) {
  if (std::isnan(v)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << v;
  return out.str();
}

std::vector<std::string> methods_of(const BenchmarkResult& r) {
  std::vector<std::string> out;
  for (const auto& row : r.rows) {
    bool seen = false;
    for (const auto& m : out) seen = seen || m == row.method;
    if (!seen) out.push_back(row.method);
  }
  return out;
}

std::vector<std::string> shapes_of(const BenchmarkResult& r) {
  std::vector<std::string> out;
  for (const auto& row : r.rows) {
    if (out.empty() || out.back() != row.shape) out.push_back(row.shape);
  }
  return out;
}

const BenchmarkRow* find(const BenchmarkResult& r, const std::string& protocol,
                         const std::string& shape, const std::string& method) {
  for (const auto& row : r.rows) {
    if (row.protocol == protocol && row.shape == shape && row.method == method) return &row;
  }
  return nullptr;
}

template <typename Get>
double mean_of(const BenchmarkResult& r, const std::string& protocol, const std::string& method,
               Get get) {
  double sum = 0.0;
  int n = 0;
  for (const auto& row : r.rows) {
    if (row.protocol == protocol && row.method == method) {
      sum += get(row);
      ++n;
    }
  }
  return n > 0 ? sum / n : kNaN;
}

// Medians too: a few diverging roll-outs (GMR-EM, LWPR) set the means of path metrics.
template <typename Get>
double median_of(const BenchmarkResult& r, const std::string& protocol, const std::string& method,
                 Get get) {
  std::vector<double> values;
  for (const auto& row : r.rows) {
    if (row.protocol == protocol && row.method == method) values.push_back(get(row));
  }
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

std::string benchmark_markdown(const BenchmarkResult& r) {
  const auto methods = methods_of(r);
  const auto shapes = shapes_of(r);
  std::ostringstream md;
  md << "# Table I on LASA (" << shapes.size() << " shapes, run time " << fmt(r.run_time_s, 1)
     << " s)\n\n";
  md << "## Paper protocol (all demos): e_bar of Eq. 3 (mean of square roots, all samples) / "
        "e_bar* (samples moving at >= 1% of the peak speed) / model size / verifier pass rate "
        "(16x16 grid, box +50%)\n\n| shape |";
  for (const auto& m : methods) {
    md << " " << m << " e_bar | " << m << " e_bar* | " << m << " size | " << m << " stable |";
  }
  md << "\n|---|";
  for (size_t i = 0; i < methods.size(); ++i) md << "---:|---:|---:|---:|";
  md << "\n";
  for (const auto& s : shapes) {
    md << "| " << s << " |";
    for (const auto& m : methods) {
      const BenchmarkRow* row = find(r, "paper", s, m);
      if (row == nullptr) {
        md << " | | | |";
        continue;
      }
      md << " " << fmt(row->ebar) << " | " << fmt(row->ebar_moving) << " | " << row->size << " | "
         << fmt(100.0 * row->verified_fraction, 1) << "% |";
    }
    md << "\n";
  }
  md << "| **mean** |";
  for (const auto& m : methods) {
    md << " **" << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return x.ebar; }))
       << "** | **"
       << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return x.ebar_moving; }))
       << "** | "
       << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return double(x.size); }), 1)
       << " | "
       << fmt(100.0 *
                  mean_of(r, "paper", m, [](const BenchmarkRow& x) { return x.verified_fraction; }),
              1)
       << "% |";
  }
  md << "\n\n### Paper protocol, means over shapes\n\n| method | e_bar (mean of roots) | e_bar "
        "(root of mean) | e_bar* | size | parameters | stable starts | shapes 100% stable | SEA | "
        "Frechet | DTW / length | train time [s] "
        "|\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& m : methods) {
    int all_stable = 0, n = 0;
    for (const auto& row : r.rows) {
      if (row.protocol == "paper" && row.method == m) {
        ++n;
        all_stable += row.verified_fraction == 1.0 ? 1 : 0;
      }
    }
    md << "| " << m << " | "
       << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return x.ebar; })) << " | "
       << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return x.ebar_root_of_mean; }))
       << " | " << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return x.ebar_moving; }))
       << " | "
       << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return double(x.size); }), 1)
       << " | "
       << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return double(x.parameters); }), 0)
       << " | "
       << fmt(100.0 *
                  mean_of(r, "paper", m, [](const BenchmarkRow& x) { return x.verified_fraction; }),
              1)
       << "% | " << all_stable << "/" << n << " | "
       << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return x.sea; }), 1) << " | "
       << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return x.frechet; }), 2) << " | "
       << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return x.dtw_per_length; }), 3)
       << " | "
       << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return x.train_time_s; }), 3)
       << " |\n";
  }
  const double trainer_ebar =
      mean_of(r, "paper", "BM", [](const BenchmarkRow& x) { return x.ebar_trainer; });
  if (!std::isnan(trainer_ebar)) {
    md << "\nBM's own e_bar (training report, on the trainer's aligned and trimmed samples), mean "
          "over shapes: "
       << fmt(trainer_ebar) << " (paper, Table I: BM 0.1887, GMR-EM 0.1538, LWPR 0.2013, DMP "
       << "1.6809).\n";
  }
  if (!r.notes.empty()) {
    md << "\nNotes:\n";
    for (const auto& n : r.notes) md << "- " << n << "\n";
  }
  md << "\n## Train/test protocol (demos 1-4 train, 5-7 test, every second sample)\n\n"
        "| shape | method | RMSE train | RMSE test | e_dot train | e_dot test | DTWD train | "
        "DTWD test | size |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& s : shapes) {
    for (const auto& m : methods) {
      const BenchmarkRow* row = find(r, "train/test", s, m);
      if (row == nullptr) continue;
      md << "| " << s << " | " << m << " | " << fmt(row->rmse_train, 2) << " | "
         << fmt(row->rmse_test, 2) << " | " << fmt(row->edot_train, 3) << " | "
         << fmt(row->edot_test, 3) << " | " << fmt(row->dtwd_train, 0) << " | "
         << fmt(row->dtwd_test, 0) << " | " << row->size << " |\n";
    }
  }
  md << "\n### Train/test protocol, means and medians over shapes (LASA's stored SEDS results over "
        "26 "
        "shapes: RMSE 3.58 / 6.34, e_dot 0.066 / 0.099, DTWD 2782 / 3954, K 5.7)\n\n"
        "| method | RMSE train | RMSE test | e_dot train | e_dot test | DTWD train | DTWD test | "
        "size |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
  const auto stat_rows = [&](const char* label, auto stat) {
    for (const auto& m : methods) {
      const std::string p = "train/test";
      md << "| " << m << " (" << label << ") | "
         << fmt(stat(r, p, m, [](const BenchmarkRow& x) { return x.rmse_train; }), 2) << " | "
         << fmt(stat(r, p, m, [](const BenchmarkRow& x) { return x.rmse_test; }), 2) << " | "
         << fmt(stat(r, p, m, [](const BenchmarkRow& x) { return x.edot_train; }), 3) << " | "
         << fmt(stat(r, p, m, [](const BenchmarkRow& x) { return x.edot_test; }), 3) << " | "
         << fmt(stat(r, p, m, [](const BenchmarkRow& x) { return x.dtwd_train; }), 0) << " | "
         << fmt(stat(r, p, m, [](const BenchmarkRow& x) { return x.dtwd_test; }), 0) << " | "
         << fmt(stat(r, p, m, [](const BenchmarkRow& x) { return double(x.size); }), 1) << " |\n";
    }
  };
  stat_rows("mean", [](const BenchmarkResult& res, const std::string& p, const std::string& m,
                       auto get) { return mean_of(res, p, m, get); });
  stat_rows("median", [](const BenchmarkResult& res, const std::string& p, const std::string& m,
                         auto get) { return median_of(res, p, m, get); });
  return md.str();
}

std::string benchmark_csv(const BenchmarkResult& r) {
  std::ostringstream csv;
  csv << "protocol,shape,method,size,parameters,train_time_s,ebar,ebar_root_of_mean,ebar_moving,"
         "ebar_trainer,"
         "verified_fraction,sea,frechet,dtw_per_length,rmse_train,rmse_test,edot_train,"
         "edot_test,dtwd_train,dtwd_test\n";
  csv << std::setprecision(9);
  auto num = [](double v) { return std::isnan(v) ? std::string() : fmt(v, 9); };
  for (const auto& row : r.rows) {
    csv << row.protocol << "," << row.shape << "," << row.method << "," << row.size << ","
        << row.parameters << "," << num(row.train_time_s) << "," << num(row.ebar) << ","
        << num(row.ebar_root_of_mean) << "," << num(row.ebar_moving) << "," << num(row.ebar_trainer)
        << "," << num(row.verified_fraction) << "," << num(row.sea) << "," << num(row.frechet)
        << "," << num(row.dtw_per_length) << "," << num(row.rmse_train) << "," << num(row.rmse_test)
        << "," << num(row.edot_train) << "," << num(row.edot_test) << "," << num(row.dtwd_train)
        << "," << num(row.dtwd_test) << "\n";
  }
  return csv.str();
}

std::string benchmark_summary(const BenchmarkResult& r) {
  std::ostringstream out;
  for (const auto& m : methods_of(r)) {
    out << "paper      " << m << ": e_bar "
        << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return x.ebar; })) << ", e_bar* "
        << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return x.ebar_moving; }));
    if (m == "BM") {
      out << ", trainer's e_bar "
          << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return x.ebar_trainer; }));
    }
    out << ", size "
        << fmt(mean_of(r, "paper", m, [](const BenchmarkRow& x) { return double(x.size); }), 1)
        << ", stable starts "
        << fmt(100.0 * mean_of(r, "paper", m,
                               [](const BenchmarkRow& x) { return x.verified_fraction; }),
               1)
        << "%\n";
  }
  for (const auto& m : methods_of(r)) {
    const std::string p = "train/test";
    out << "train/test " << m << ": RMSE "
        << fmt(mean_of(r, p, m, [](const BenchmarkRow& x) { return x.rmse_train; }), 2) << " / "
        << fmt(mean_of(r, p, m, [](const BenchmarkRow& x) { return x.rmse_test; }), 2) << ", e_dot "
        << fmt(mean_of(r, p, m, [](const BenchmarkRow& x) { return x.edot_train; }), 3) << " / "
        << fmt(mean_of(r, p, m, [](const BenchmarkRow& x) { return x.edot_test; }), 3) << ", DTWD "
        << fmt(mean_of(r, p, m, [](const BenchmarkRow& x) { return x.dtwd_train; }), 0) << " / "
        << fmt(mean_of(r, p, m, [](const BenchmarkRow& x) { return x.dtwd_test; }), 0) << ", size "
        << fmt(mean_of(r, p, m, [](const BenchmarkRow& x) { return double(x.size); }), 1) << "\n";
  }
  for (const auto& n : r.notes) out << "note: " << n << "\n";
  out << "run time " << fmt(r.run_time_s, 1) << " s\n";
  return out.str();
}

}  // namespace bmds::evaluation
