#include "bmds/evaluation/field_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bmds/trainer/random.hpp"

namespace bmds::evaluation {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Keeps the largest value seen; NaN counts as the worst (infinite).
void worst(double& max, double value) {
  if (!(value <= max)) max = std::isnan(value) ? kInf : value;
}

Eigen::VectorXd uniform_in(const Box& box, trainer::Random& rng) {
  Eigen::VectorXd x(box.min.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = rng.uniform(box.min[i], box.max[i]);
  return x;
}

// Grid points (d = 2: per_axis^2 over the box, cell centres) or per_axis^2 uniform ones.
std::vector<Eigen::VectorXd> probe_points(const Box& box, int per_axis, trainer::Random& rng) {
  std::vector<Eigen::VectorXd> out;
  if (box.min.size() == 2) {
    for (int i = 0; i < per_axis; ++i) {
      for (int j = 0; j < per_axis; ++j) {
        const Eigen::Vector2d u((i + 0.5) / per_axis, (j + 0.5) / per_axis);
        out.push_back(box.min + u.cwiseProduct(box.max - box.min));
      }
    }
    return out;
  }
  for (int n = 0; n < per_axis * per_axis; ++n) out.push_back(uniform_in(box, rng));
  return out;
}

struct Line {
  Eigen::VectorXd from, to;
};

// d = 2: `count` lines along each axis, evenly spaced; otherwise `count` random chords.
std::vector<Line> probe_lines(const Box& box, int count, trainer::Random& rng) {
  std::vector<Line> out;
  const Eigen::Index d = box.min.size();
  if (d == 2) {
    for (int axis = 0; axis < 2; ++axis) {
      for (int n = 0; n < count; ++n) {
        Eigen::VectorXd a = box.min, b = box.max;
        const int other = 1 - axis;
        const double at = box.min[other] + (n + 0.5) / count * (box.max[other] - box.min[other]);
        a[other] = b[other] = at;
        out.push_back({a, b});
      }
    }
    return out;
  }
  for (int n = 0; n < count; ++n) out.push_back({uniform_in(box, rng), uniform_in(box, rng)});
  return out;
}

void probe_speed(const MotionModel& model, const FieldMetricsOptions& o, trainer::Random& rng,
                 FieldMetrics& m) {
  m.max_speed = 0.0;
  for (const Eigen::VectorXd& x : probe_points(o.box, o.grid, rng)) {
    const double speed = model.velocity(x).norm() / o.peak_speed;
    ++m.probes;
    if (!(speed <= m.max_speed)) m.max_speed_at = x;
    worst(m.max_speed, speed);
  }
}

void probe_continuity(const MotionModel& model, const FieldMetricsOptions& o, trainer::Random& rng,
                      FieldMetrics& m) {
  const double step = 1e-4 * o.length;
  m.max_jump = 0.0;
  for (const Line& line : probe_lines(o.box, o.lines, rng)) {
    const Eigen::VectorXd span = line.to - line.from;
    const int steps = static_cast<int>(std::ceil(span.norm() / step));
    const Eigen::VectorXd delta = span * (step / span.norm());
    Eigen::VectorXd x = line.from;
    Eigen::VectorXd f = model.velocity(x);
    for (int s = 0; s < steps; ++s) {
      x += delta;
      const Eigen::VectorXd next = model.velocity(x);
      const double jump = (next - f).norm() / o.peak_speed;
      ++m.steps;
      if (!(jump <= m.max_jump)) m.max_jump_at = x;
      worst(m.max_jump, jump);
      f = next;
    }
  }
}

// Along roll-outs through the model's own integration (every method, a DMP too): speed and
// acceleration from the recorded states' finite differences, which for an autonomous field
// integrated by explicit Euler are f itself.
void probe_rollouts(const MotionModel& model, const FieldMetricsOptions& o,
                    const std::vector<Eigen::VectorXd>& starts, FieldMetrics& m) {
  RolloutOptions ro;
  ro.target = o.target;
  ro.dt_s = o.dt_s;
  ro.time_limit_s = o.time_limit_s;
  ro.tolerance = 1e-3 * o.length;
  for (const Eigen::VectorXd& start : starts) {
    ++m.rollouts;
    const Trajectory t = model.rollout(start, ro);
    const Eigen::Index n = t.pos.cols();
    for (Eigen::Index i = 1; i < n; ++i) {
      const Eigen::VectorXd v = (t.pos.col(i) - t.pos.col(i - 1)) / t.dt_s;
      worst(m.max_rollout_speed, v.norm() / o.peak_speed);
      if (i + 1 < n) {
        const Eigen::VectorXd next = (t.pos.col(i + 1) - t.pos.col(i)) / t.dt_s;
        worst(m.max_acceleration, (next - v).norm() / t.dt_s / o.peak_acceleration);
      }
    }
    if (t.end == RolloutEnd::kNonFinite) worst(m.max_acceleration, kInf);
  }
}

}  // namespace

void demo_peaks(const trainer::Demonstrations& demos, double& peak_speed,
                double& peak_acceleration) {
  peak_speed = peak_acceleration = 0.0;
  for (const auto& demo : demos) {
    peak_speed = std::max(peak_speed, demo.vel.colwise().norm().maxCoeff());
    for (Eigen::Index t = 1; t < demo.vel.cols(); ++t) {
      const double dt = demo.time[t] - demo.time[t - 1];
      if (dt > 0.0)
        peak_acceleration =
            std::max(peak_acceleration, (demo.vel.col(t) - demo.vel.col(t - 1)).norm() / dt);
    }
  }
}

FieldMetrics measure_field(const MotionModel& model, const FieldMetricsOptions& o,
                           const std::vector<Eigen::VectorXd>& extra_starts) {
  if (!(o.peak_speed > 0.0) || !(o.peak_acceleration > 0.0) || !(o.length > 0.0))
    throw std::invalid_argument("field metrics need a positive peak speed, acceleration, length");
  FieldMetrics m;
  trainer::Random rng(o.seed);
  if (model.is_autonomous()) {  // a DMP's command is not a function of position alone
    probe_speed(model, o, rng, m);
    probe_continuity(model, o, rng, m);
  }
  std::vector<Eigen::VectorXd> starts = probe_points(o.box, o.rollout_grid, rng);
  starts.insert(starts.end(), extra_starts.begin(), extra_starts.end());
  probe_rollouts(model, o, starts, m);
  return m;
}

FieldMetrics measure_robot_feel(const MotionModel& model, const trainer::Demonstrations& demos,
                                const Box& box, const Eigen::VectorXd& target) {
  FieldMetricsOptions fo;
  fo.grid = 100;
  fo.lines = 16;
  fo.rollout_grid = 8;
  fo.box = enlarge(box, 2.0);
  fo.target = target;
  fo.length = box.diagonal();
  demo_peaks(demos, fo.peak_speed, fo.peak_acceleration);
  std::vector<Eigen::VectorXd> starts;
  for (const auto& demo : demos) starts.push_back(demo.pos.col(0));
  return measure_field(model, fo, starts);
}

}  // namespace bmds::evaluation
