#include "bmds/firmware_sim/katana_task.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "bmds/firmware_sim/joint_demos_csv.hpp"
#include "bmds/runtime/random.hpp"

namespace bmds::fw::katana {

namespace {

/// Minimum-jerk profile 10 s^3 - 15 s^4 + 6 s^5: zero velocity and acceleration at both ends,
/// the classic model of human point-to-point reaching (Flash & Hogan).
double min_jerk(double s) {
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

/// Uniform Catmull-Rom spline through the points, u in [0, 1] spread evenly over segments.
Eigen::Vector3d catmull_rom(const std::vector<Eigen::Vector3d>& p, double u) {
  const int segments = static_cast<int>(p.size()) - 1;
  double x = u * segments;
  int i = static_cast<int>(std::floor(x));
  if (i >= segments) i = segments - 1;
  if (i < 0) i = 0;
  const double t = x - i;
  const Eigen::Vector3d& p1 = p[static_cast<std::size_t>(i)];
  const Eigen::Vector3d& p2 = p[static_cast<std::size_t>(i + 1)];
  const Eigen::Vector3d p0 = i > 0 ? p[static_cast<std::size_t>(i - 1)] : 2 * p1 - p2;
  const Eigen::Vector3d p3 =
      i + 2 <= segments ? p[static_cast<std::size_t>(i + 2)] : Eigen::Vector3d(2 * p2 - p1);
  const double t2 = t * t, t3 = t2 * t;
  return 0.5 * ((2 * p1) + (-p0 + p2) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t2 +
                (-p0 + 3 * p1 - 3 * p2 + p3) * t3);
}

/// The spline by arc length: the point at fraction `fraction` of the path length (so that the
/// minimum-jerk timing applies to the distance travelled, not to the segment index).
class ArcLengthPath {
 public:
  explicit ArcLengthPath(const std::vector<Eigen::Vector3d>& way) : way_(way) {
    const int n = 2000;
    length_.push_back(0.0);
    Eigen::Vector3d prev = catmull_rom(way_, 0.0);
    for (int i = 1; i <= n; ++i) {
      const Eigen::Vector3d p = catmull_rom(way_, static_cast<double>(i) / n);
      length_.push_back(length_.back() + (p - prev).norm());
      prev = p;
    }
  }
  Eigen::Vector3d at(double fraction) const {
    const double target = fraction * length_.back();
    std::size_t lo = 0, hi = length_.size() - 1;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      (length_[mid] < target ? lo : hi) = mid;
    }
    const double span = length_[hi] - length_[lo];
    const double w = span > 0.0 ? (target - length_[lo]) / span : 0.0;
    const double n = static_cast<double>(length_.size() - 1);
    return catmull_rom(way_, (static_cast<double>(lo) + w) / n);
  }

 private:
  std::vector<Eigen::Vector3d> way_;
  std::vector<double> length_;
};

}  // namespace

std::array<double, kJoints> target_joints(const Task& task) noexcept {
  std::array<double, kJoints> q{};
  inverse(task.target_m, task.target_pitch_rad, 1, q.data());
  q[4] = task.target_roll_rad;
  q[5] = task.target_gripper_rad;
  return q;
}

double clearance_m(const Task& task, const double* q) noexcept {
  const ArmPoints p = forward(q);
  double d = task.box.distance(p.shoulder, p.elbow);
  d = std::fmin(d, task.box.distance(p.elbow, p.wrist));
  d = std::fmin(d, task.box.distance(p.wrist, p.tool));
  return d;
}

std::vector<Demo> generate_demos(const Task& task, int count, std::uint64_t seed, double dt_s) {
  if (count < 1 || count > 50) throw std::invalid_argument("demo count must be 1..50");
  if (!(dt_s >= 0.001 && dt_s <= 0.1)) throw std::invalid_argument("dt must be 0.001..0.1 s");
  bmds::Random<bmds::SplitMix64> rng(seed);
  const std::array<double, kJoints> goal = target_joints(task);
  std::vector<Demo> demos;
  int attempts = 0;
  while (static_cast<int>(demos.size()) < count) {
    if (++attempts > 100 * count) throw std::runtime_error("could not draw collision-free demos");
    // Start poses spread over the far side of the box; each demo a different one.
    const double spread = (static_cast<double>(demos.size()) + rng.uniform()) / count;  // 0..1
    const Eigen::Vector3d start(0.19 + 0.08 * spread + rng.uniform(-0.01, 0.01),
                                0.22 + rng.uniform(-0.03, 0.05), 0.05 + rng.uniform(0.0, 0.06));
    const double pitch0 = rng.uniform(2.2, 2.9);
    const double roll0 = rng.uniform(-0.8, 0.8);
    const double grip0 = rng.uniform(-0.3, 0.9);
    const double top = task.box.max_m.z();
    // Waypoints: lift, over the box (with a personal choice of height and line), above the
    // target, down onto it.
    std::vector<Eigen::Vector3d> way = {
        start,
        start + Eigen::Vector3d(rng.uniform(-0.02, 0.02), rng.uniform(-0.05, -0.02),
                                rng.uniform(0.09, 0.13)),
        Eigen::Vector3d(0.27 + rng.uniform(-0.03, 0.03), rng.uniform(-0.02, 0.02),
                        top + rng.uniform(0.09, 0.13)),
        task.target_m + Eigen::Vector3d(rng.uniform(-0.02, 0.02), rng.uniform(0.03, 0.06),
                                        rng.uniform(0.07, 0.11)),
        task.target_m};
    const double duration_s = rng.uniform(3.6, 4.6);
    const ArcLengthPath path(way);
    // Smooth personal deviations that vanish at both ends: sum_k a_k sin(k pi s).
    double wobble[3][3];
    for (auto& axis : wobble)
      for (double& a : axis) a = rng.uniform(-0.004, 0.004);
    const double pitch_wobble = rng.uniform(-0.08, 0.08);

    Demo demo;
    const int samples = static_cast<int>(std::ceil(duration_s / dt_s)) + 1;
    bool ok = true;
    double min_clear = 1e9;
    for (int i = 0; i < samples && ok; ++i) {
      const double s = std::fmin(1.0, i * dt_s / duration_s);
      const double u = min_jerk(s);
      std::array<double, kJoints> q{};
      if (i == samples - 1) {
        q = goal;  // exactly the common target
      } else {
        Eigen::Vector3d p = path.at(u);
        for (int a = 0; a < 3; ++a)
          for (int k = 0; k < 3; ++k) p[a] += wobble[a][k] * std::sin((k + 1) * M_PI * s);
        const double pitch =
            pitch0 + (task.target_pitch_rad - pitch0) * u + pitch_wobble * std::sin(M_PI * s);
        if (!inverse(p, pitch, 1, q.data())) {
          ok = false;
          break;
        }
        q[4] = roll0 + (task.target_roll_rad - roll0) * u;
        q[5] = grip0 + (task.target_gripper_rad - grip0) * u;
      }
      if (!within_limits(q.data())) ok = false;
      min_clear = std::fmin(min_clear, clearance_m(task, q.data()));
      demo.t_s.push_back(i * dt_s);
      demo.q_rad.push_back(q);
    }
    if (!ok || min_clear < task.demo_clearance_m) continue;
    // The last sample is the goal; make the time axis end exactly at the duration grid.
    demo.min_clearance_m = min_clear;
    demo.v_rad_s.resize(demo.q_rad.size());
    const std::size_t n = demo.q_rad.size();
    for (std::size_t i = 0; i < n; ++i) {
      for (int j = 0; j < kJoints; ++j) {
        double v = 0.0;  // at rest at both ends
        if (i > 0 && i + 1 < n)
          v = (demo.q_rad[i + 1][static_cast<std::size_t>(j)] -
               demo.q_rad[i - 1][static_cast<std::size_t>(j)]) /
              (demo.t_s[i + 1] - demo.t_s[i - 1]);
        demo.v_rad_s[i][static_cast<std::size_t>(j)] = v;
        demo.max_speed_rad_s = std::fmax(demo.max_speed_rad_s, std::fabs(v));
      }
    }
    bool slow_enough = true;
    for (std::size_t i = 0; i < n; ++i)
      for (int j = 0; j < kJoints; ++j)
        if (std::fabs(demo.v_rad_s[i][static_cast<std::size_t>(j)]) > 0.8 * kVelocityLimitRadS[j])
          slow_enough = false;
    if (!slow_enough) continue;
    demos.push_back(std::move(demo));
  }
  return demos;
}

std::string demos_to_csv(const std::vector<Demo>& demos) {
  return joint_demos_to_csv(demos);
}

}  // namespace bmds::fw::katana
