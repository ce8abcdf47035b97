// Section V, step 1 of the paper (and docs/interpretation.md, "Preprocessing").
#include <cmath>
#include <stdexcept>

#include "bmds/trainer/training_data.hpp"

namespace bmds::trainer {
namespace {

Eigen::MatrixXd forward_differences(const Eigen::MatrixXd& pos, const Eigen::VectorXd& time) {
  const Eigen::Index n = pos.cols();
  Eigen::MatrixXd vel(pos.rows(), n);
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    vel.col(k) = (pos.col(k + 1) - pos.col(k)) / (time[k + 1] - time[k]);
  }
  vel.col(n - 1) = vel.col(n - 2);  // the forward scheme has no last sample: hold the previous
  return vel;
}

// Keeps the columns flagged in `keep`.
Eigen::MatrixXd keep_columns(const Eigen::MatrixXd& m, const std::vector<bool>& keep) {
  Eigen::Index count = 0;
  for (bool k : keep) count += k ? 1 : 0;
  Eigen::MatrixXd out(m.rows(), count);
  Eigen::Index j = 0;
  for (Eigen::Index i = 0; i < m.cols(); ++i) {
    if (keep[static_cast<size_t>(i)]) out.col(j++) = m.col(i);
  }
  return out;
}

Eigen::VectorXd keep_entries(const Eigen::VectorXd& v, const std::vector<bool>& keep) {
  return keep_columns(v.transpose(), keep).transpose();
}

}  // namespace

PreprocessedDemos preprocess(const Demonstrations& demos, const TrainParameters& params) {
  if (demos.empty()) throw std::invalid_argument("no demonstrations");
  PreprocessedDemos out;
  out.dim = static_cast<int>(demos.front().pos.rows());
  const int d = out.dim;

  // The target: the paper assumes one; take the mean of the last points and shift it to 0.
  out.target = Eigen::VectorXd::Zero(d);
  for (const Demonstration& demo : demos) out.target += demo.pos.col(demo.pos.cols() - 1);
  out.target /= static_cast<double>(demos.size());

  double dt_sum = 0.0;
  Eigen::Index dt_count = 0;
  for (size_t i = 0; i < demos.size(); ++i) {
    const Demonstration& demo = demos[i];
    Eigen::MatrixXd pos = demo.pos.colwise() - out.target;
    Eigen::MatrixXd vel;
    if (demo.vel.size() > 0) {
      vel = demo.vel;
      // LASA pads the last velocity with 0 after an abrupt stop: hold the previous sample.
      if (vel.col(vel.cols() - 1).isZero(0.0)) vel.col(vel.cols() - 1) = vel.col(vel.cols() - 2);
    } else {
      vel = forward_differences(pos, demo.time);
    }
    const Eigen::Index n = pos.cols();
    const Eigen::VectorXd speed = vel.colwise().norm().transpose();
    const double peak = speed.maxCoeff();
    if (!(peak > 0.0)) throw std::invalid_argument(demo.source + ": the demonstration never moves");

    // Demos start at rest, which makes the error's magnitude term explode: drop the slow start.
    std::vector<bool> keep(static_cast<size_t>(n), true);
    int leading = 0;
    while (leading < n - 2 && speed[leading] < params.start_speed_fraction * peak) {
      keep[static_cast<size_t>(leading++)] = false;
    }
    // Assumption 1 of the paper: no zero velocity before the target. Stationary samples are
    // dropped; the alignment then interpolates across the pause.
    int stationary = 0;
    for (Eigen::Index k = leading; k + 1 < n; ++k) {
      if (speed[k] <= 1e-12 * peak) {
        keep[static_cast<size_t>(k)] = false;
        ++stationary;
      }
    }
    if (stationary > 0) {
      out.warnings.push_back(demo.source + ": " + std::to_string(stationary) +
                             " samples with zero velocity before the end violate the paper's "
                             "assumption 1; they were dropped and the alignment interpolates "
                             "across the pause");
    }
    out.starts.push_back(pos.col(0));
    out.pos.push_back(keep_columns(pos, keep));
    out.vel.push_back(keep_columns(vel, keep));
    out.time.push_back(keep_entries(demo.time, keep));
    out.dropped_leading.push_back(leading);
    out.dropped_stationary.push_back(stationary);
    out.v_max = std::max(out.v_max, peak);
    out.max_duration = std::max(out.max_duration, demo.time[n - 1] - demo.time[0]);
    dt_sum += demo.time[n - 1] - demo.time[0];
    dt_count += n - 1;
  }
  out.mean_dt = dt_sum / static_cast<double>(dt_count);

  out.box_min = Eigen::VectorXd::Constant(d, std::numeric_limits<double>::infinity());
  out.box_max = -out.box_min;
  for (size_t i = 0; i < demos.size(); ++i) {
    const Eigen::MatrixXd all = demos[i].pos.colwise() - out.target;  // the untrimmed motion
    out.box_min = out.box_min.cwiseMin(all.rowwise().minCoeff());
    out.box_max = out.box_max.cwiseMax(all.rowwise().maxCoeff());
  }
  out.diag = (out.box_max - out.box_min).norm();
  if (!(out.diag > 0.0)) throw std::invalid_argument("the demonstrations do not move");
  return out;
}

AlignedDemos align(const PreprocessedDemos& demos, int num_samples) {
  if (num_samples < 5) throw std::invalid_argument("T (--samples) must be at least 5");
  AlignedDemos out;
  out.dim = demos.dim;
  out.num_demos = static_cast<int>(demos.pos.size());
  out.num_samples = num_samples;
  out.pos.assign(static_cast<size_t>(num_samples), Eigen::MatrixXd(demos.dim, out.num_demos));
  out.vel = out.pos;
  for (int i = 0; i < out.num_demos; ++i) {
    const Eigen::MatrixXd& pos = demos.pos[static_cast<size_t>(i)];
    const Eigen::MatrixXd& vel = demos.vel[static_cast<size_t>(i)];
    const Eigen::VectorXd& time = demos.time[static_cast<size_t>(i)];
    const Eigen::Index n = pos.cols();
    const double t0 = time[0];
    const double span = time[n - 1] - t0;
    Eigen::Index seg = 0;
    for (int j = 0; j < num_samples; ++j) {
      // Instant j of the normalized time s in [0, 1]; aligned index T-1-j (reversed order).
      const double s = static_cast<double>(j) / (num_samples - 1);
      const double t = t0 + s * span;
      while (seg + 2 < n && time[seg + 1] < t) ++seg;
      const double w = std::clamp((t - time[seg]) / (time[seg + 1] - time[seg]), 0.0, 1.0);
      const size_t at = static_cast<size_t>(num_samples - 1 - j);
      out.pos[at].col(i) = (1.0 - w) * pos.col(seg) + w * pos.col(seg + 1);
      out.vel[at].col(i) = (1.0 - w) * vel.col(seg) + w * vel.col(seg + 1);
    }
  }
  return out;
}

}  // namespace bmds::trainer
