// The bundled example: a quarter spiral into the origin, demonstrated a few times "by hand".
#include "bmds/trainer/example_demonstrations.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include "bmds/runtime/random.hpp"

namespace bmds::trainer {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt_s = 0.005;  // uniform sample period

// The example's noise: the runtime's Random over std::mt19937_64 (seeded directly), and normal
// deviates from + and * alone, so that the demonstrations have the same bits on every libm.
using ExampleRandom = bmds::Random<std::mt19937_64>;

// Approximately standard normal (Irwin-Hall: the sum of 12 uniforms minus 6; bounded by +-6,
// which is what small noise wants anyway).
double bounded_normal(ExampleRandom& random) {
  double sum = 0.0;
  for (int i = 0; i < 12; ++i) sum += random.uniform();
  return sum - 6.0;
}

// Minimum-jerk profile s^3 (10 - 15 s + 6 s^2) and its derivative 30 s^2 (1 - s)^2: the
// bell-shaped speed of human reaching motions.
double min_jerk(double s) {
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}
double min_jerk_rate(double s) {
  return 30.0 * s * s * (1.0 - s) * (1.0 - s);
}

struct DemoParameters {
  double radius;       // start distance from the target
  double start_angle;  // polar angle of the start [rad]
  double cut;          // the profile runs over s in [0, cut]: cut < 1 ends before rest
  double duration_s;
  double amp_x[3], amp_y[3], phase_x[3], phase_y[3];  // smooth noise, see below
};

DemoParameters draw_parameters(ExampleRandom& random) {
  DemoParameters p{};
  p.radius = 30.0 + 1.5 * bounded_normal(random);
  p.start_angle = kPi + 0.06 * bounded_normal(random);
  p.cut = 0.94 + 0.02 * random.uniform();
  p.duration_s = 3.0 + 1.5 * random.uniform();
  for (int j = 0; j < 3; ++j) {
    p.amp_x[j] = 0.4 / (j + 1) * bounded_normal(random);
    p.amp_y[j] = 0.4 / (j + 1) * bounded_normal(random);
    p.phase_x[j] = 2.0 * kPi * random.uniform();
    p.phase_y[j] = 2.0 * kPi * random.uniform();
  }
  return p;
}

Demonstration make_demo(const DemoParameters& p, const std::string& source) {
  const auto samples = static_cast<Eigen::Index>(std::lround(p.duration_s / kDt_s)) + 1;
  const double duration_s = static_cast<double>(samples - 1) * kDt_s;
  const double profile_end = min_jerk(p.cut);
  Demonstration demo;
  demo.source = source;
  demo.pos.resize(2, samples);
  demo.vel.resize(2, samples);
  demo.time.resize(samples);
  for (Eigen::Index i = 0; i < samples; ++i) {
    const double tau = static_cast<double>(i) / static_cast<double>(samples - 1);  // 0 .. 1
    // Path parameter u(tau) in [0, 1], u(1) = 1 exactly; du/dt by the chain rule.
    const double u = min_jerk(p.cut * tau) / profile_end;
    const double du_dt = p.cut * min_jerk_rate(p.cut * tau) / profile_end / duration_s;
    // Quarter spiral: radius shrinks linearly to 0 while the angle turns by -pi/2.
    const double w = 1.0 - u;  // exactly 0 at the end
    const double r = p.radius * w;
    const double theta = p.start_angle - 0.5 * kPi * u;
    const double c = std::cos(theta), s = std::sin(theta);
    double x = r * c, y = r * s;
    double dx = -p.radius * c + r * 0.5 * kPi * s;  // d/du
    double dy = -p.radius * s - r * 0.5 * kPi * c;
    // Smooth noise (1 - u) sum_j a_j sin(j pi u + phi_j): moves the start, vanishes at the end.
    for (int j = 0; j < 3; ++j) {
      const double k = (j + 1) * kPi;
      const double sx = std::sin(k * u + p.phase_x[j]), sy = std::sin(k * u + p.phase_y[j]);
      const double cx = std::cos(k * u + p.phase_x[j]), cy = std::cos(k * u + p.phase_y[j]);
      x += w * p.amp_x[j] * sx;
      y += w * p.amp_y[j] * sy;
      dx += p.amp_x[j] * (w * k * cx - sx);
      dy += p.amp_y[j] * (w * k * cy - sy);
    }
    // + 0.0 turns a -0.0 at the target into +0.0.
    demo.pos(0, i) = x + 0.0;
    demo.pos(1, i) = y + 0.0;
    demo.vel(0, i) = dx * du_dt;
    demo.vel(1, i) = dy * du_dt;
    demo.time[i] = static_cast<double>(i) * kDt_s;
  }
  return demo;
}

}  // namespace

Demonstrations make_example_demonstrations(std::uint64_t seed, int num_demos) {
  if (num_demos < 1 || num_demos > 1000) {
    throw std::invalid_argument("example: number of demos must be in 1..1000, got " +
                                std::to_string(num_demos));
  }
  ExampleRandom random(seed);
  Demonstrations demos;
  demos.reserve(static_cast<std::size_t>(num_demos));
  for (int k = 0; k < num_demos; ++k) {
    const DemoParameters p = draw_parameters(random);
    demos.push_back(
        make_demo(p, "example(seed " + std::to_string(seed) + "): demo " + std::to_string(k + 1)));
  }
  return demos;
}

}  // namespace bmds::trainer
