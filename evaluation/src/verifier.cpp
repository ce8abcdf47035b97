#include "bmds/evaluation/verifier.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

namespace bmds::evaluation {

Box demos_box(const trainer::Demonstrations& demos) {
  if (demos.empty()) throw std::invalid_argument("bounding box of no demonstrations");
  Box box{demos[0].pos.rowwise().minCoeff(), demos[0].pos.rowwise().maxCoeff()};
  for (const auto& demo : demos) {
    box.min = box.min.cwiseMin(demo.pos.rowwise().minCoeff());
    box.max = box.max.cwiseMax(demo.pos.rowwise().maxCoeff());
  }
  return box;
}

Box model_box(const model::ModelFile& model) {
  // The report is free-form JSON: its box is used only when it is d finite numbers a side,
  // min <= max (a file edited into anything else falls back to the Gaussians' extent).
  const auto side = [&](const char* key, Eigen::VectorXd& out) {
    const auto& report = model.report;
    if (!report.is_object() || !report.contains(key)) return false;
    const auto& j = report.at(key);
    if (!j.is_array() || static_cast<int>(j.size()) != model.dim) return false;
    out.resize(model.dim);
    for (int i = 0; i < model.dim; ++i) {
      const auto& x = j[static_cast<std::size_t>(i)];
      if (!x.is_number() || !std::isfinite(x.get<double>())) return false;
      out[i] = x.get<double>();
    }
    return true;
  };
  Eigen::VectorXd lo, hi;
  if (side("box_min", lo) && side("box_max", hi) && (lo.array() <= hi.array()).all()) {
    return Box{lo, hi};
  }
  Box box{model.target, model.target};
  for (const auto& g : model.gaussians) {
    const Eigen::VectorXd mu = g.mu.head(model.dim) + model.target;  // file is target-centred
    box.min = box.min.cwiseMin(mu);
    box.max = box.max.cwiseMax(mu);
  }
  return box;
}

double default_verify_dt(const model::ModelFile& model) {
  double fastest = 0.0;
  for (const auto& g : model.gaussians) fastest = std::max(fastest, g.A.norm());
  return fastest > 0.0 ? std::min(0.05, 0.1 / fastest) : 0.01;
}

Box enlarge(const Box& box, double fraction) {
  const Eigen::VectorXd grow = 0.5 * fraction * (box.max - box.min);
  return Box{box.min - grow, box.max + grow};
}

namespace {

// Classifies a start that did not converge from its recorded path: stuck (its last quarter
// stays within a small ball: a spurious attractor), circling (still moving in its last
// quarter, but passing again near its final state: a limit cycle), or neither (too slow).
Finding classify(const Trajectory& path, const Eigen::VectorXd& start, double small) {
  Finding f;
  f.starts = 1;
  f.example_start = start;
  f.location = path.final_state;
  if (path.end == RolloutEnd::kDiverged || path.end == RolloutEnd::kNonFinite) {
    f.kind = Finding::Kind::kDiverged;
    return f;
  }
  if (path.end == RolloutEnd::kStalled) {  // an exact equilibrium away from the target
    f.kind = Finding::Kind::kSpuriousAttractor;
    return f;
  }
  const Eigen::Index n = path.pos.cols();
  const Eigen::Index from = n - std::max<Eigen::Index>(n / 4, 1);
  const Eigen::MatrixXd tail = path.pos.rightCols(n - from);
  // Centre of the bounding box: unbiased for a cycle even when the tail is not whole periods.
  const Eigen::VectorXd centre = 0.5 * (tail.rowwise().minCoeff() + tail.rowwise().maxCoeff());
  const double radius = (tail.colwise() - centre).colwise().norm().maxCoeff();
  if (radius <= small) {
    f.kind = Finding::Kind::kSpuriousAttractor;
    f.location = centre;
    f.radius = radius;
    return f;
  }
  // Revisit test: some earlier tail point (well before the end) is close to the final state.
  const Eigen::VectorXd last = tail.col(tail.cols() - 1);
  double max_from_last = 0.0;
  for (Eigen::Index i = tail.cols() - 1; i >= 0; --i) {
    const double dist = (tail.col(i) - last).norm();
    max_from_last = std::max(max_from_last, dist);
    if (max_from_last > 0.5 * radius && dist < 0.05 * radius) {
      f.kind = Finding::Kind::kLimitCycle;
      f.location = centre;
      f.radius = radius;
      return f;
    }
  }
  f.kind = Finding::Kind::kTooSlow;
  return f;
}

void merge(std::vector<Finding>& findings, const Finding& f, double same_place) {
  for (Finding& g : findings) {
    if (g.kind == f.kind && (g.location - f.location).norm() <= same_place) {
      ++g.starts;
      return;
    }
  }
  findings.push_back(f);
}

std::vector<Eigen::VectorXd> grid_starts(const Box& box, int n) {
  std::vector<Eigen::VectorXd> out;
  const Eigen::Index d = box.min.size();
  auto coord = [&](Eigen::Index axis, int i) {
    return n == 1 ? 0.5 * (box.min[axis] + box.max[axis])
                  : box.min[axis] + (box.max[axis] - box.min[axis]) * i / (n - 1);
  };
  if (d == 1) {
    for (int i = 0; i < n; ++i) out.push_back(Eigen::VectorXd::Constant(1, coord(0, i)));
  } else if (d == 2) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) out.push_back(Eigen::Vector2d(coord(0, i), coord(1, j)));
    }
  }
  return out;
}

}  // namespace

bool VerifyReport::passed() const {
  return converged() == total() && total() > 0;
}
int VerifyReport::total() const {
  int n = 0;
  for (const auto& s : sets) n += s.total;
  return n;
}
int VerifyReport::converged() const {
  int n = 0;
  for (const auto& s : sets) n += s.converged;
  return n;
}

VerifyReport verify(const MotionModel& model, const VerifyOptions& options) {
  const int d = model.dim();
  if (options.box.min.size() != d || options.box.max.size() != d || options.target.size() != d) {
    throw std::invalid_argument("verify: box/target dimension differs from the model's");
  }
  const double diag = options.box.diagonal();
  VerifyReport report;
  report.tolerance = options.tolerance > 0.0 ? options.tolerance : 1e-3 * diag;
  RolloutOptions ro;
  ro.target = options.target;
  ro.dt_s = options.dt_s;
  ro.time_limit_s = options.time_limit_s;
  ro.tolerance = report.tolerance;
  ro.settle_steps = 100;         // passing through the tolerance ball is not converging
  ro.stall_speed = 1e-9 * diag;  // [length/s]: no motion at all
  ro.divergence_radius = 10.0 * diag + (options.target - options.box.min).norm();
  const long steps = static_cast<long>(std::ceil(options.time_limit_s / options.dt_s));
  ro.record_every = static_cast<int>(std::max<long>(1, steps / 4000));

  std::vector<std::pair<std::string, std::vector<Eigen::VectorXd>>> sets;
  if (d <= 2) {
    sets.emplace_back(std::to_string(options.coarse_grid) +
                          (d == 2 ? "x" + std::to_string(options.coarse_grid) : "") + " grid",
                      grid_starts(options.box, options.coarse_grid));
    if (options.fine_grid > 0 && d == 2) {
      sets.emplace_back(
          std::to_string(options.fine_grid) + "x" + std::to_string(options.fine_grid) + " grid",
          grid_starts(options.box, options.fine_grid));
    }
  }
  if (options.random_starts > 0) {
    std::mt19937_64 rng(options.seed);
    std::vector<Eigen::VectorXd> starts;
    for (int s = 0; s < options.random_starts; ++s) {
      Eigen::VectorXd x(d);
      for (int i = 0; i < d; ++i) {
        x[i] = std::uniform_real_distribution<double>(options.box.min[i], options.box.max[i])(rng);
      }
      starts.push_back(x);
    }
    sets.emplace_back(std::to_string(options.random_starts) + " random (seed " +
                          std::to_string(options.seed) + ")",
                      starts);
  }
  for (const auto& [name, starts] : sets) {
    StartSet set;
    set.name = name;
    for (const Eigen::VectorXd& start : starts) {
      ++set.total;
      const Trajectory path = model.rollout(start, ro);
      if (path.end == RolloutEnd::kConverged) {
        ++set.converged;
        if (path.duration_s >= set.slowest_s) {
          set.slowest_s = path.duration_s;
          set.slowest_start = start;
        }
      } else {
        merge(report.findings, classify(path, start, 10.0 * report.tolerance), 0.02 * diag);
      }
    }
    report.sets.push_back(set);
  }
  return report;
}

const char* to_string(Finding::Kind kind) {
  switch (kind) {
    case Finding::Kind::kSpuriousAttractor:
      return "spurious attractor";
    case Finding::Kind::kLimitCycle:
      return "limit cycle";
    case Finding::Kind::kDiverged:
      return "diverged";
    case Finding::Kind::kTooSlow:
      return "not converged within the time limit (still moving)";
  }
  return "?";
}

namespace {
std::string vec(const Eigen::VectorXd& v) {
  std::ostringstream out;
  out << "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v[i];
  out << ")";
  return out.str();
}
}  // namespace

std::string format_report(const VerifyReport& report, const VerifyOptions& options) {
  std::ostringstream out;
  out << "box " << vec(options.box.min) << " .. " << vec(options.box.max) << ", target "
      << vec(options.target) << "\n";
  out << "tolerance " << report.tolerance << ", time limit " << options.time_limit_s
      << " s, Euler dt " << options.dt_s << " s\n";
  for (const auto& s : report.sets) {
    out << s.name << ": " << s.converged << "/" << s.total << " converged ("
        << 100.0 * s.converged / std::max(1, s.total) << "%)";
    if (s.converged > 0) out << ", slowest " << s.slowest_s << " s from " << vec(s.slowest_start);
    out << "\n";
  }
  for (const auto& f : report.findings) {
    out << "FAIL " << to_string(f.kind) << " at " << vec(f.location);
    if (f.kind == Finding::Kind::kLimitCycle) out << " radius " << f.radius;
    out << " (" << f.starts << " start(s), e.g. from " << vec(f.example_start) << ")\n";
  }
  out << (report.passed() ? "PASS" : "FAIL") << ": " << report.converged() << "/" << report.total()
      << " starts converged\n";
  return out.str();
}

}  // namespace bmds::evaluation
