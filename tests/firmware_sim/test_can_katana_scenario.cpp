// The Katana obstacle scenario of the main job (scripts/run-main), asserted: a BM model trained
// on the generated demonstrations (count 5, seed 2, `bmds train` at its defaults: the smooth
// field with a Lyapunov function in 6-D, as the main job trains it) drives the six
// simulated servos over the virtual CAN bus from every demo start and from 20 random starts near
// them, with a push mid-motion (elbow +0.1 rad at 2 s). Every run must end with the tool within
// 1 cm of the target, keep the arm's links 2 cm from the box, command nothing outside the
// limits, raise no fault, and have re-synchronized after the push and converged again. The
// model's sampled certificate holds, and its field converges from random starts over the demos'
// box x1.5.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bmds/firmware_sim/katana_task.hpp"
#include "bmds/runtime/random.hpp"
#include "katana_rig_fixture.hpp"
#include "support/trajectories.hpp"
#include "trained_model.hpp"

using namespace bmds::fw;
using Joints = std::array<double, katana::kJoints>;

namespace {

constexpr double kToleranceM = 0.01;  // final tool error
constexpr double kClearanceM = 0.02;  // links from the box
constexpr std::uint64_t kPushAtUs = 2000000;
constexpr int kPushJoint = 2;  // elbow (0-based)
constexpr double kPushRad = 0.1;
constexpr std::uint64_t kDurationUs = 10000000;

struct Run {
  double final_error_m = 0, min_clearance_m = 1e9, error_at_push_m = 0, settle_s = -1;
  double worst_limit_margin_rad = 1e9;  // true joint angles inside their ranges
  std::uint64_t violations = 0, resyncs = 0, clamped = 0;
  bool fault = false;
};

template <typename View>
Run run_from(const View& model, const Joints& start, const katana::Task& task) {
  auto rig = test::make_rig(model, 1, 0, start.data());
  rig->add_push(kPushJoint, ExternalPush{kPushAtUs, kPushRad, 0.0, 50000});
  Run r;
  rig->run_until(kDurationUs, [&](std::uint64_t t) {
    if (t % 10000 != 0) return;  // sample every 10 ms, as bmds_katana_sim does
    double q[katana::kJoints];
    rig->angles(q);
    r.min_clearance_m = std::fmin(r.min_clearance_m, katana::clearance_m(task, q));
    for (int j = 0; j < katana::kJoints; ++j)
      r.worst_limit_margin_rad =
          std::fmin(r.worst_limit_margin_rad,
                    std::fmin(q[j] - katana::kMinAngleRad[j], katana::kMaxAngleRad[j] - q[j]));
    const double error = (katana::forward(q).tool - task.target_m).norm();
    if (t == kPushAtUs) r.error_at_push_m = error;
    if (error > kToleranceM)
      r.settle_s = -1;
    else if (r.settle_s < 0)
      r.settle_s = static_cast<double>(t) * 1e-6;
  });
  double q[katana::kJoints];
  rig->angles(q);
  r.final_error_m = (katana::forward(q).tool - task.target_m).norm();
  r.violations = rig->monitor().violations();
  r.resyncs = rig->controller().stats().resyncs;
  r.fault = rig->controller().fault().reason != ControllerFault::kNone;
  for (int j = 0; j < katana::kJoints; ++j) r.clamped += rig->servo(j).stats().setpoints_clamped;
  return r;
}

// Converged / all of 256 random starts over the demos' box x1.5 (joint space), integrated
// independently of the trainer (tests/support/trajectories.hpp).
bmds::test::Rollouts box_rollouts(const bmds::model::ModelFile& model,
                                  const std::vector<katana::Demo>& demos) {
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(katana::kJoints, 1e300), hi = -lo;
  for (const auto& d : demos) {
    for (const Joints& q : d.q_rad) {
      const Eigen::Map<const Eigen::VectorXd> x(q.data(), katana::kJoints);
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
  }
  bmds::Random<bmds::SplitMix64> rng(7);
  std::vector<Eigen::VectorXd> starts;
  for (int i = 0; i < 256; ++i) {
    Eigen::VectorXd x(katana::kJoints);
    for (int j = 0; j < katana::kJoints; ++j) {
      const double half = 0.75 * (hi[j] - lo[j]), centre = 0.5 * (hi[j] + lo[j]);
      x[j] = rng.uniform(centre - half, centre + half);
    }
    starts.push_back(x);
  }
  return bmds::test::rollouts(model, starts, 0.01 * (hi - lo).norm(), 0.005, 60.0);
}

}  // namespace

TEST_CASE("Katana obstacle task: the trained model closed loop over the bus, with a push") {
  const katana::Task task;
  const std::uint64_t demo_seed = 2, start_seed = 1001;
  INFO("demo seed " << demo_seed << ", random-start seed " << start_seed);
  const auto demos = katana::generate_demos(task, 5, demo_seed, 0.01);
  const auto model =
      test::train_on_csv<katana::kJoints>(katana::demos_to_csv(demos), "katana_scenario_demos.csv");
  const int k = model->view.num_gaussians;
  INFO("trained K = " << k);
  REQUIRE(k >= 2);
  // The 6-D model's certificate on 50,000 fresh points: (b) fails at no more of them than in the
  // initial model, and at none where the initial model holds.
  const auto& certificate = model->result.report.certificate;
  INFO("(b) at " << certificate.b_failed << " validation points, the initial model at "
                 << certificate.b_allowed << ", new " << certificate.b_new);
  CHECK(certificate.holds);
  CHECK(certificate.b_new == 0);
  // Its field converges from everywhere in the box x1.5. The control: the same Gaussians
  // without the Lyapunov function end at the band's spurious equilibria from some starts.
  const auto shipped = box_rollouts(model->result.model, demos);
  bmds::model::ModelFile without = model->result.model;
  without.field.lyapunov.resize(0, 0);
  const auto blended = box_rollouts(without, demos);
  std::printf("katana box x1.5: %d of %d random starts converge (without V: %d)\n",
              shipped.converged, shipped.starts, blended.converged);
  CHECK(shipped.converged == shipped.starts);
  CHECK(blended.converged < blended.starts);

  // Starts: every demo's first sample, then 20 within +-0.05 rad of them (bmds_katana_sim's rule).
  std::vector<Joints> starts;
  for (const auto& d : demos) starts.push_back(d.q_rad.front());
  bmds::Random<bmds::SplitMix64> rng(start_seed);
  for (int i = 0; i < 20; ++i) {
    Joints q = starts[static_cast<std::size_t>(i % 5)];
    for (int j = 0; j < katana::kJoints; ++j) {
      double& v = q[static_cast<std::size_t>(j)];
      v = std::fmin(std::fmax(v + rng.uniform(-0.05, 0.05), katana::kMinAngleRad[j] + 0.05),
                    katana::kMaxAngleRad[j] - 0.05);
    }
    starts.push_back(q);
  }

  double worst_error = 0, worst_clearance = 1e9, worst_settle = 0, worst_margin = 1e9;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    INFO("run " << i + 1 << (i < 5 ? " (demo start)" : " (random start)"));
    const Run r = run_from(model->view, starts[i], task);
    INFO("final error " << r.final_error_m << " m, clearance " << r.min_clearance_m
                        << " m, error at the push " << r.error_at_push_m << " m, settled at "
                        << r.settle_s << " s");
    CHECK(r.error_at_push_m > 0.05);  // the push comes mid-motion, not at the target
    CHECK(r.resyncs >= 1);            // ... it was seen, and the DS restarted from it
    CHECK(r.final_error_m <= kToleranceM);
    CHECK(r.settle_s > 2.0);  // converged after the push, and stayed
    CHECK(r.min_clearance_m >= kClearanceM);
    CHECK(r.violations == 0);
    CHECK(r.clamped == 0);
    CHECK(r.worst_limit_margin_rad > 0.0);
    CHECK_FALSE(r.fault);
    worst_error = std::fmax(worst_error, r.final_error_m);
    worst_clearance = std::fmin(worst_clearance, r.min_clearance_m);
    worst_settle = std::fmax(worst_settle, r.settle_s);
    worst_margin = std::fmin(worst_margin, r.worst_limit_margin_rad);
  }
  std::printf(
      "katana scenario: K = %d, %zu runs; worst final error %.2e m (tolerance %.3f), worst "
      "clearance %.4f m (required %.3f), latest settling %.2f s, closest joint limit %.3f rad\n",
      k, starts.size(), worst_error, kToleranceM, worst_clearance, kClearanceM, worst_settle,
      worst_margin);
}
