// Loading a set of demonstration files and the checks that concern the set as a whole.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "bmds/model/input_error.hpp"
#include "bmds/model/printable.hpp"
#include "bmds/trainer/input_limits.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "demo_values.hpp"

namespace bmds::trainer {
namespace {

std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// Where in a demo the first value that breaks the rules of demo_values.hpp is, or nullopt.
std::optional<std::string> first_bad_value(const Eigen::MatrixXd& m, const char* what) {
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      if (const auto problem = value_problem(m(r, c))) {
        return std::string(what) + " at row " + std::to_string(r + 1) + ", sample " +
               std::to_string(c + 1) + ": " + *problem;
      }
    }
  }
  return std::nullopt;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// "demos{3}: " for the demo "a.mat: demos{3}" of file "a.mat" (the file is named anyway).
std::string who(const Demonstration& demo, const std::string& file) {
  const std::string& source = demo.source;
  if (source == file) return "";
  if (source.compare(0, file.size() + 2, file + ": ") == 0)
    return source.substr(file.size() + 2) + ": ";
  return source + ": ";
}

// One file name per demo (for InputError::file), `files[i]` belonging to `demos[i]`.
void check_set(const Demonstrations& demos, const std::vector<std::string>& files,
               const LoadOptions& options) {
  if (demos.empty()) throw model::InputError("input", 0, "", "no demonstrations");
  check_load_options(options);
  const Demonstration& first = demos.front();
  const Eigen::Index d = first.pos.rows();
  for (std::size_t i = 0; i < demos.size(); ++i) {
    const Demonstration& demo = demos[i];
    // Per-demo invariants: the loaders guarantee them, callers that build demos in code may not.
    auto fail = [&](const std::string& problem) {
      throw model::InputError(files[i], 0, "", who(demo, files[i]) + problem);
    };
    if (demo.pos.rows() != d) {
      fail("dimension d = " + std::to_string(demo.pos.rows()) + ", but " + first.source +
           " has d = " + std::to_string(d) + " (all demos must have the same dimension)");
    }
    if (d < 1 || d > kMaxInputDim) {
      fail("dimension d = " + std::to_string(d) + " outside 1.." + std::to_string(kMaxInputDim));
    }
    const Eigen::Index samples = demo.pos.cols();
    if (samples < 3) fail("only " + std::to_string(samples) + " samples; at least 3 are needed");
    if (samples > kMaxSamplesPerDemo) {
      fail(std::to_string(samples) + " samples, above the limit of " +
           std::to_string(kMaxSamplesPerDemo));
    }
    if (const auto bad = first_bad_value(demo.pos, "position")) fail(*bad);
    if (demo.vel.size() != 0 && (demo.vel.rows() != d || demo.vel.cols() != samples)) {
      fail("velocity shape differs from the position shape");
    }
    if (const auto bad = first_bad_value(demo.vel, "velocity")) fail(*bad);
    if (demo.time.size() != samples) fail("number of time stamps differs from the sample count");
    if (const auto bad = first_bad_value(demo.time.transpose(), "time")) fail(*bad);
    for (Eigen::Index s = 1; s < samples; ++s) {
      if (const auto problem = time_step_problem(demo.time[s - 1], demo.time[s])) {
        fail("sample " + std::to_string(s + 1) + ": " + *problem);
      }
    }
  }

  // The paper assumes one target: all demos end (nearly) at the same point. The scale is the
  // diagonal L of the bounding box of all positions, as in the trainer's regularization.
  Eigen::VectorXd lo = first.pos.rowwise().minCoeff();
  Eigen::VectorXd hi = first.pos.rowwise().maxCoeff();
  Eigen::VectorXd mean_end = Eigen::VectorXd::Zero(d);
  for (const Demonstration& demo : demos) {
    lo = lo.cwiseMin(demo.pos.rowwise().minCoeff());
    hi = hi.cwiseMax(demo.pos.rowwise().maxCoeff());
    mean_end += demo.pos.col(demo.pos.cols() - 1);
  }
  mean_end /= static_cast<double>(demos.size());
  const double diagonal = (hi - lo).norm();
  const double allowed = options.end_tolerance_rel * diagonal;
  std::size_t worst = 0;
  double worst_distance = -1.0;
  for (std::size_t i = 0; i < demos.size(); ++i) {
    const double distance = (demos[i].pos.col(demos[i].pos.cols() - 1) - mean_end).norm();
    if (distance > worst_distance) {
      worst_distance = distance;
      worst = i;
    }
  }
  if (worst_distance > allowed) {
    throw model::InputError(
        files[worst], 0, "",
        who(demos[worst], files[worst]) + "ends " + short_number(worst_distance) +
            " away from the mean end point of all demos (the target); allowed: " +
            short_number(options.end_tolerance_rel) + " x bounding-box diagonal " +
            short_number(diagonal) + " = " + short_number(allowed) +
            " (the paper assumes one target shared by all demonstrations)");
  }
}

}  // namespace

void check_load_options(const LoadOptions& options) {
  if (options.dt) {
    if (const auto problem = dt_problem(*options.dt))
      throw model::InputError("options", 0, "dt", *problem);
  }
  if (!(options.end_tolerance_rel >= 0.0 && options.end_tolerance_rel <= 1.0)) {
    throw model::InputError(
        "options", 0, "end_tolerance_rel",
        "must be finite and in [0, 1], found " + short_number(options.end_tolerance_rel));
  }
}

Demonstrations load_demonstrations(const std::vector<std::string>& paths,
                                   const LoadOptions& options) {
  if (paths.empty()) throw model::InputError("input", 0, "", "no input files given");
  check_load_options(options);
  Demonstrations all;
  std::vector<std::string> files;
  long values = 0;
  for (const std::string& path : paths) {
    const std::string ext = lower_extension(path);
    Demonstrations loaded;
    if (ext == ".mat") {
      loaded = load_mat(path);
    } else if (ext == ".csv") {
      loaded = load_csv(path, options);
    } else {
      throw model::InputError(
          path, 0, "",
          "unknown file type " + model::printable(ext) + " (expected .mat (LASA) or .csv)");
    }
    for (Demonstration& demo : loaded) {
      values += static_cast<long>(demo.pos.size() + demo.vel.size() + demo.time.size());
      all.push_back(std::move(demo));
      files.push_back(path);
    }
    // Each file kept its own limits; together they may not exceed them either.
    if (all.size() > static_cast<std::size_t>(kMaxDemos)) {
      throw model::InputError(path, 0, "",
                              "the inputs hold " + std::to_string(all.size()) +
                                  " demonstrations up to this file, above the limit of " +
                                  std::to_string(kMaxDemos));
    }
    if (values > kMaxValues) {
      throw model::InputError(path, 0, "",
                              "the inputs hold " + std::to_string(values) +
                                  " numbers up to this file, above the limit of " +
                                  std::to_string(kMaxValues));
    }
  }
  check_set(all, files, options);
  return all;
}

void check_demonstrations(const Demonstrations& demos, const LoadOptions& options) {
  std::vector<std::string> files;
  files.reserve(demos.size());
  for (const Demonstration& demo : demos) files.push_back(demo.source);
  check_set(demos, files, options);
}

}  // namespace bmds::trainer
