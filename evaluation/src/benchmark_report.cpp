// The benchmark's reports (benchmark.hpp): Markdown, CSV and the console summary, all generated
// from one list of metrics. Method means compare methods over the same shapes: those on which
// every method has a row under that protocol.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "bmds/evaluation/benchmark.hpp"

namespace bmds::evaluation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One column of the CSV and of the tables that name it. To add a metric: a BenchmarkRow field,
/// an entry here (the CSV gains it at that position), and its id in the tables below.
struct Metric {
  const char* id;       ///< CSV column
  const char* heading;  ///< Markdown column heading
  double (*get)(const BenchmarkRow&);
  int digits;          ///< per-shape cells
  int mean_digits;     ///< means and medians
  double scale = 1.0;  ///< shown as value x scale (100: a percentage)
  const char* unit = "";
};

const std::vector<Metric>& metrics() {
  static const std::vector<Metric> all = {
      {"size", "size", [](const BenchmarkRow& r) { return double(r.size); }, 0, 1},
      {"parameters", "parameters", [](const BenchmarkRow& r) { return double(r.parameters); }, 0,
       0},
      {"train_time_s", "train time [s]", [](const BenchmarkRow& r) { return r.train_time_s; }, 3,
       3},
      {"ebar", "e_bar", [](const BenchmarkRow& r) { return r.ebar; }, 4, 4},
      {"ebar_root_of_mean", "e_bar (root of mean)",
       [](const BenchmarkRow& r) { return r.ebar_root_of_mean; }, 4, 4},
      {"ebar_moving", "e_bar*", [](const BenchmarkRow& r) { return r.ebar_moving; }, 4, 4},
      {"ebar_trainer", "trainer's e_bar", [](const BenchmarkRow& r) { return r.ebar_trainer; }, 4,
       4},
      {"verified_fraction", "stable starts",
       [](const BenchmarkRow& r) { return r.verified_fraction; }, 1, 1, 100.0, "%"},
      {"sea", "SEA", [](const BenchmarkRow& r) { return r.sea; }, 1, 1},
      {"frechet", "Frechet", [](const BenchmarkRow& r) { return r.frechet; }, 2, 2},
      {"dtw_per_length", "DTW / length", [](const BenchmarkRow& r) { return r.dtw_per_length; }, 3,
       3},
      {"rmse_train", "RMSE train", [](const BenchmarkRow& r) { return r.rmse_train; }, 2, 2},
      {"rmse_test", "RMSE test", [](const BenchmarkRow& r) { return r.rmse_test; }, 2, 2},
      {"edot_train", "e_dot train", [](const BenchmarkRow& r) { return r.edot_train; }, 3, 3},
      {"edot_test", "e_dot test", [](const BenchmarkRow& r) { return r.edot_test; }, 3, 3},
      {"dtwd_train", "DTWD train", [](const BenchmarkRow& r) { return r.dtwd_train; }, 0, 0},
      {"dtwd_test", "DTWD test", [](const BenchmarkRow& r) { return r.dtwd_test; }, 0, 0},
      {"max_speed", "speed (box x3)", [](const BenchmarkRow& r) { return r.max_speed; }, 2, 2},
      {"max_rollout_speed", "speed (roll-outs)",
       [](const BenchmarkRow& r) { return r.max_rollout_speed; }, 2, 2},
      {"max_jump", "jump", [](const BenchmarkRow& r) { return r.max_jump; }, 3, 3},
      {"max_acceleration", "acceleration", [](const BenchmarkRow& r) { return r.max_acceleration; },
       1, 1},
      {"verified_wide", "converged (x1.5, x3, x10)",
       [](const BenchmarkRow& r) { return r.verified_wide; }, 1, 1, 100.0, "%"},
  };
  return all;
}

const Metric& metric(const std::string& id) {
  for (const Metric& m : metrics()) {
    if (id == m.id) return m;
  }
  throw std::logic_error("benchmark report: no metric " + id);
}

// The tables, by metric id.
const std::vector<std::string> kPaperShapeColumns = {"ebar", "ebar_moving", "size",
                                                     "verified_fraction"};
const std::vector<std::string> kPaperMeanColumns = {
    "ebar", "ebar_root_of_mean", "ebar_moving",    "size",        "parameters", "verified_fraction",
    "sea",  "frechet",           "dtw_per_length", "train_time_s"};
const std::vector<std::string> kTrainTestColumns = {
    "rmse_train", "rmse_test", "edot_train", "edot_test", "dtwd_train", "dtwd_test", "size"};
const std::vector<std::string> kFeelColumns = {"max_speed", "max_rollout_speed", "max_jump",
                                               "max_acceleration", "verified_wide"};

const char* const kPaper = "paper";
const char* const kTrainTest = "train/test";

std::string fmt(double v, int digits) {
  if (std::isnan(v)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v;
  return out.str();
}

std::string cell(const Metric& m, double v, int digits) {
  return std::isnan(v) ? "-" : fmt(m.scale * v, digits) + m.unit;
}

std::vector<std::string> methods_of(const BenchmarkResult& r) {
  std::vector<std::string> out;
  for (const auto& row : r.rows) {
    if (std::find(out.begin(), out.end(), row.method) == out.end()) out.push_back(row.method);
  }
  return out;
}

std::vector<std::string> shapes_of(const BenchmarkResult& r) {
  std::vector<std::string> out;
  for (const auto& row : r.rows) {
    if (std::find(out.begin(), out.end(), row.shape) == out.end()) out.push_back(row.shape);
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

/// The shapes on which every method has a row under `protocol`, and those it leaves out.
struct ShapeSet {
  std::vector<std::string> common, left_out;
};

ShapeSet common_shapes(const BenchmarkResult& r, const std::string& protocol) {
  ShapeSet set;
  const auto methods = methods_of(r);
  for (const auto& shape : shapes_of(r)) {
    bool all = true;
    for (const auto& m : methods) all = all && find(r, protocol, shape, m) != nullptr;
    (all ? set.common : set.left_out).push_back(shape);
  }
  return set;
}

/// The values of one metric for one method over `shapes` (NaN: not applicable, left out).
std::vector<double> values(const BenchmarkResult& r, const std::string& protocol,
                           const std::string& method, const std::vector<std::string>& shapes,
                           const Metric& m) {
  std::vector<double> out;
  for (const auto& shape : shapes) {
    const BenchmarkRow* row = find(r, protocol, shape, method);
    if (row != nullptr && !std::isnan(m.get(*row))) out.push_back(m.get(*row));
  }
  return out;
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

// Medians too: a few diverging roll-outs (GMR-EM, LWPR) set the means of path metrics.
double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

/// "over the N shapes every method has a row for (left out: ...)".
std::string over(const ShapeSet& set) {
  std::string out =
      "over the " + std::to_string(set.common.size()) + " shapes on which every method has a model";
  if (!set.left_out.empty()) out += " (left out: " + join(set.left_out) + ")";
  return out;
}

void header_row(std::ostringstream& md, const std::vector<std::string>& first,
                const std::vector<std::string>& headings) {
  md << "|";
  for (const auto& h : first) md << " " << h << " |";
  for (const auto& h : headings) md << " " << h << " |";
  md << "\n|";
  for (size_t i = 0; i < first.size(); ++i) md << "---|";
  for (size_t i = 0; i < headings.size(); ++i) md << "---:|";
  md << "\n";
}

void paper_tables(std::ostringstream& md, const BenchmarkResult& r) {
  const auto methods = methods_of(r);
  const ShapeSet set = common_shapes(r, kPaper);
  md << "## Paper protocol (all demos)\n\n"
        "e_bar of Eq. 3 (mean of square roots, all samples), e_bar* (samples moving at >= 1% of "
        "the peak speed), model size, stable starts (verifier, 16x16 grid over the demos' box "
        "+50%). The **mean** row is "
     << over(set) << ".\n\n";
  std::vector<std::string> headings;
  for (const auto& m : methods) {
    for (const auto& id : kPaperShapeColumns) headings.push_back(m + " " + metric(id).heading);
  }
  header_row(md, {"shape"}, headings);
  for (const auto& shape : shapes_of(r)) {
    md << "| " << shape << " |";
    for (const auto& m : methods) {
      const BenchmarkRow* row = find(r, kPaper, shape, m);
      for (const auto& id : kPaperShapeColumns) {
        const Metric& x = metric(id);
        md << " " << (row == nullptr ? "" : cell(x, x.get(*row), x.digits)) << " |";
      }
    }
    md << "\n";
  }
  md << "| **mean** |";
  for (const auto& m : methods) {
    for (const auto& id : kPaperShapeColumns) {
      const Metric& x = metric(id);
      md << " " << cell(x, mean(values(r, kPaper, m, set.common, x)), x.mean_digits) << " |";
    }
  }
  md << "\n\n### Paper protocol: means " << over(set) << "\n\n";
  std::vector<std::string> mean_headings;
  for (const auto& id : kPaperMeanColumns) mean_headings.push_back(metric(id).heading);
  mean_headings.push_back("shapes 100% stable");
  header_row(md, {"method"}, mean_headings);
  for (const auto& m : methods) {
    md << "| " << m << " |";
    for (const auto& id : kPaperMeanColumns) {
      const Metric& x = metric(id);
      md << " " << cell(x, mean(values(r, kPaper, m, set.common, x)), x.mean_digits) << " |";
    }
    const auto stable = values(r, kPaper, m, set.common, metric("verified_fraction"));
    md << " " << std::count(stable.begin(), stable.end(), 1.0) << "/" << set.common.size()
       << " |\n";
  }
  const auto trained = values(r, kPaper, "BM", shapes_of(r), metric("ebar_trainer"));
  if (!trained.empty()) {
    md << "\nBM's own e_bar (its training report, on the trainer's aligned and trimmed samples), "
          "mean over the "
       << trained.size() << " shapes BM trained: " << fmt(mean(trained), 4)
       << " (the paper's Table I: BM 0.1887, GMR-EM 0.1538, LWPR 0.2013, DMP 1.6809).\n";
  }
}

void verification_table(std::ostringstream& md, const BenchmarkResult& r) {
  if (r.verifications.empty()) return;
  md << "\n## Stability verifier on the BM models (paper protocol)\n\n"
        "What `bmds verify OUT/models/<shape>.json --lasa-shape <shape>` reports: 16x16 and "
        "64x64 grids and 256 random starts over the demos' box +50%, tolerance 1e-3 of its "
        "diagonal, 60 s per start, its default Euler step.\n\n"
        "| shape | result | converged | failures | slowest start | verify time [s] |\n"
        "|---|---|---:|---:|---|---:|\n";
  int passed = 0;
  for (const BmVerification& v : r.verifications) {
    passed += v.passed ? 1 : 0;
    md << "| " << v.shape << " | " << (v.passed ? "PASS" : "FAIL") << " | " << v.converged << "/"
       << v.total << " | " << v.findings << " | " << fmt(v.slowest_s, 2) << " s from "
       << v.slowest_start << " | " << fmt(v.time_s, 2) << " |\n";
  }
  md << "\n" << passed << " of " << r.verifications.size() << " BM models pass.\n";
}

// One table per shape and method, then means and medians over the shapes every method has.
void shape_and_mean_tables(std::ostringstream& md, const BenchmarkResult& r,
                           const std::vector<std::string>& columns, const std::string& means_title,
                           const std::string& means_note) {
  const auto methods = methods_of(r);
  const ShapeSet set = common_shapes(r, kTrainTest);
  std::vector<std::string> headings;
  for (const auto& id : columns) headings.push_back(metric(id).heading);
  header_row(md, {"shape", "method"}, headings);
  for (const auto& shape : shapes_of(r)) {
    for (const auto& m : methods) {
      const BenchmarkRow* row = find(r, kTrainTest, shape, m);
      if (row == nullptr) continue;
      md << "| " << shape << " | " << m << " |";
      for (const auto& id : columns) {
        const Metric& x = metric(id);
        md << " " << cell(x, x.get(*row), x.digits) << " |";
      }
      md << "\n";
    }
  }
  md << "\n### " << means_title << " " << over(set) << "\n\n" << means_note;
  header_row(md, {"method"}, headings);
  for (const char* stat : {"mean", "median"}) {
    for (const auto& m : methods) {
      md << "| " << m << " (" << stat << ") |";
      for (const auto& id : columns) {
        const Metric& x = metric(id);
        const auto v = values(r, kTrainTest, m, set.common, x);
        md << " " << cell(x, std::string(stat) == "mean" ? mean(v) : median(v), x.mean_digits)
           << " |";
      }
      md << "\n";
    }
  }
}

void train_test_tables(std::ostringstream& md, const BenchmarkResult& r) {
  md << "\n## Train/test protocol (demos 1-4 train, 5-7 test, every second sample)\n\n";
  shape_and_mean_tables(md, r, kTrainTestColumns, "Train/test protocol: means and medians",
                        "For comparison, LASA's stored SEDS results over its 26 shapes: RMSE 3.58 "
                        "/ 6.34, e_dot 0.066 / 0.099, DTWD 2782 / 3954, K 5.7.\n\n");
  md << "\n## Train/test protocol: what a robot feels\n\nRelative to the training demos' peak "
        "speed and acceleration: the largest speed over the demos' box x3 and along roll-outs "
        "(an 8 x 8 grid over the box x3 and the demos' starts), the largest velocity jump "
        "between points 1e-4 L apart, the largest acceleration along those roll-outs, and the "
        "converged starts of grids over the box x1.5 and x3 and 64 random starts out to x10. "
        "A DMP is no field of position: no speed or jump over the box.\n\n";
  shape_and_mean_tables(md, r, kFeelColumns, "What a robot feels: means and medians", "");
}

}  // namespace

std::string benchmark_markdown(const BenchmarkResult& r) {
  std::ostringstream md;
  md << "# Table I on LASA: BM against GMR-EM, LWPR and DMP\n\n"
        "Generated by `bmds benchmark` (do not edit: regenerate; commentary: "
        "docs/benchmark-commentary.md). "
     << shapes_of(r).size() << " shapes, methods " << join(methods_of(r)) << ", run time "
     << fmt(r.run_time_s, 1) << " s.";
  if (!r.command.empty()) md << " Command: `" << r.command << "`.";
  md << " Metrics and protocols: docs/metrics.md.\n\n";
  paper_tables(md, r);
  if (!r.notes.empty()) {
    md << "\nNotes:\n";
    for (const auto& n : r.notes) md << "- " << n << "\n";
  }
  verification_table(md, r);
  train_test_tables(md, r);
  return md.str();
}

std::string benchmark_csv(const BenchmarkResult& r) {
  std::ostringstream csv;
  csv << "protocol,shape,method";
  for (const Metric& m : metrics()) csv << "," << m.id;
  csv << "\n";
  for (const auto& row : r.rows) {
    csv << row.protocol << "," << row.shape << "," << row.method;
    for (const Metric& m : metrics()) {
      const double v = m.get(row);
      csv << ",";
      if (std::string(m.id) == "size" || std::string(m.id) == "parameters") {
        csv << static_cast<long>(v);
      } else if (!std::isnan(v)) {
        csv << fmt(v, 9);
      }
    }
    csv << "\n";
  }
  return csv.str();
}

std::string benchmark_summary(const BenchmarkResult& r) {
  std::ostringstream out;
  const struct {
    const char* protocol;
    const std::vector<std::string>* columns;
  } tables[] = {{kPaper, &kPaperMeanColumns}, {kTrainTest, &kTrainTestColumns}};
  for (const auto& t : tables) {
    const ShapeSet set = common_shapes(r, t.protocol);
    out << t.protocol << ": means " << over(set) << "\n";
    for (const auto& m : methods_of(r)) {
      out << "  " << m << ":";
      for (const auto& id : *t.columns) {
        const Metric& x = metric(id);
        out << " " << x.heading << " "
            << cell(x, mean(values(r, t.protocol, m, set.common, x)), x.mean_digits) << ";";
      }
      out << "\n";
    }
  }
  for (const BmVerification& v : r.verifications) {
    if (!v.passed)
      out << "verify: " << v.shape << " FAILS (" << v.converged << "/" << v.total << ")\n";
  }
  for (const auto& n : r.notes) out << "note: " << n << "\n";
  out << "run time " << fmt(r.run_time_s, 1) << " s\n";
  return out.str();
}

}  // namespace bmds::evaluation
