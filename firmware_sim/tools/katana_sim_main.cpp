// bmds_katana_sim: the Katana obstacle scenario closed-loop on the virtual CAN bus. The
// controller follows a trained BM model (--model, the trainer's JSON) or, without one, a linear
// joint-space attractor (a baseline that ignores the obstacle). Runs from every demo start and
// from random starts near them, optionally with a push, and reports convergence, clearance
// from the box, limit checks, faults, cycle statistics and bus load.
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bmds/firmware_sim/commanded_acceleration.hpp"
#include "bmds/firmware_sim/katana_setup.hpp"
#include "bmds/firmware_sim/katana_task.hpp"
#include "bmds/firmware_sim/linear_attractor.hpp"
#include "bmds/firmware_sim/virtual_rig.hpp"
#include "bmds/model/atomic_write.hpp"
#include "bmds/model/model_file.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/runtime/random.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "katana_plots.hpp"
#include "tool_cli.hpp"

// Built with a generated header (firmware_sim/CMakeLists.txt, BMDS_KATANA_MODEL): `--model
// generated` runs the compiled-in constexpr model, the shipping path.
#if defined(BMDS_KATANA_MODEL_HEADER)
#include BMDS_KATANA_MODEL_HEADER
#endif

using namespace bmds::fw;
using Joints = std::array<double, katana::kJoints>;
// --push drags the joint over 50 ms (a shove, peak speed pi/2 x displacement / 50 ms).
constexpr std::uint64_t kPushDurationUs = 50000;
// The commanded acceleration while the controller catches up with a push is the push's, not the
// field's: left out of the continuity figure from the push's start until this long after it.
constexpr std::uint64_t kPushRecoveryUs = 250000;

namespace {

struct Options {
  std::string demos;
  std::string model;  ///< a model file, "generated", or empty: the linear attractor
  int random_starts = 20;
  std::uint64_t seed = 1;
  std::vector<double> push;  ///< joint (1..6), time [s], displacement [rad]; empty: none
  double duration_s = 10.0;
  double tolerance_m = 0.01;
  double clearance_m = 0.02;
  std::string trace, paths, plots;  ///< empty: not written
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--demos", o.demos, "Demonstrations (CSV of bmds_katana_demos): the starts")
      ->required();
  app.add_option("--model", o.model,
                 "Model file of `bmds train`; 'generated': the model compiled in from a generated "
                 "header (if built with one); none: a linear joint-space attractor to the demos' "
                 "end (obstacle-blind)");
  app.add_option("--random-starts", o.random_starts, "Random starts near the demo starts")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app.add_option("--seed", o.seed, "Seed of the random starts and of the bus")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--push", o.push, "JOINT,AT_S,RAD: drag a joint by RAD over 50 ms at AT_S")
      ->delimiter(',')
      ->expected(3)
      ->check(cli::finite());
  app.add_option("--duration-s", o.duration_s, "Simulated time per run, in (0, 120]")
      ->check(cli::finite())
      ->capture_default_str();
  app.add_option("--tolerance-m", o.tolerance_m, "Converged: the tool within this of the target")
      ->check(cli::finite())
      ->capture_default_str();
  app.add_option("--clearance-m", o.clearance_m, "Required clearance from the box")
      ->check(cli::finite())
      ->capture_default_str();
  app.add_option("--trace", o.trace, "candump log of run 1 to write");
  app.add_option("--paths", o.paths, "Tool paths of every run to write (CSV)");
  app.add_option("--plots", o.plots,
                 "gnuplot figures PREFIX_joints.png (run 1) and PREFIX_tool_path.png");
}

void check_options(const Options& o) {
  if (!(o.duration_s > 0 && o.duration_s <= 120))
    cli::refuse("--duration-s", "must be within (0, 120]");
  if (!o.push.empty()) {
    const int joint = static_cast<int>(o.push[0]);
    if (joint < 1 || joint > katana::kJoints) cli::refuse("--push", "joint must be 1..6");
    if (!(o.push[1] >= 0 && o.push[1] <= 86400))
      cli::refuse("--push", "time must be within 0..86400 s");
    if (!(std::fabs(o.push[2]) <= 3.0))
      cli::refuse("--push", "displacement must be within -3..3 rad");
  }
}

/// What every run of the scenario shares: its starts and the demos' figures.
struct Scenario {
  std::vector<Joints> starts;  ///< every demo start, then the random starts
  int demo_count = 0;
  katana::Task task;
  double demo_acceleration = 0;  ///< the demos' largest joint acceleration [rad/s^2]
};

/// Bad input that is no usage error (a file): exit code 2 as well.
[[noreturn]] void bad_input(const std::string& message) {
  throw std::runtime_error(message);
}

/// The demos' largest joint acceleration [rad/s^2]: differences of the velocities (or, without
/// them, of the positions) over the time stamps.
double largest_demo_acceleration(const bmds::trainer::Demonstrations& demos) {
  double largest = 0;
  for (const bmds::trainer::Demonstration& demo : demos) {
    Eigen::MatrixXd vel = demo.vel;
    if (vel.size() == 0) {
      vel = Eigen::MatrixXd::Zero(demo.pos.rows(), demo.pos.cols());
      for (Eigen::Index s = 1; s < demo.pos.cols(); ++s)
        vel.col(s) = (demo.pos.col(s) - demo.pos.col(s - 1)) / (demo.time(s) - demo.time(s - 1));
    }
    for (Eigen::Index s = 1; s < vel.cols(); ++s) {
      const double dt = demo.time(s) - demo.time(s - 1);
      largest = std::fmax(largest, (vel.col(s) - vel.col(s - 1)).cwiseAbs().maxCoeff() / dt);
    }
  }
  return largest;
}

/// First sample of every demo and the last one's end, read as `bmds train` reads the file
/// (trainer::load_demonstrations: every row checked, errors naming the line and field), and the
/// demos' largest joint acceleration.
void read_demo_starts(const std::string& path, std::vector<Joints>& starts, Joints& end,
                      double& largest_acceleration) {
  const bmds::trainer::Demonstrations demos =
      bmds::trainer::load_demonstrations({path}, bmds::trainer::LoadOptions{});
  if (demos.front().pos.rows() != katana::kJoints) {
    bad_input(path + ": dimension " + std::to_string(demos.front().pos.rows()) +
              ", the Katana scenario needs 6 (joint space)");
  }
  for (const bmds::trainer::Demonstration& demo : demos) {
    Joints q{};
    for (int j = 0; j < katana::kJoints; ++j) q[static_cast<std::size_t>(j)] = demo.pos(j, 0);
    starts.push_back(q);
  }
  const Eigen::MatrixXd& last = demos.back().pos;
  for (int j = 0; j < katana::kJoints; ++j)
    end[static_cast<std::size_t>(j)] = last(j, last.cols() - 1);
  largest_acceleration = largest_demo_acceleration(demos);
}

struct RunResult {
  bool converged = false;
  double final_error_m = 0, min_clearance_m = 1e9, settle_s = -1;
  double acceleration = 0, acceleration_overall = 0;  ///< largest commanded [rad/s^2]
  std::uint64_t violations = 0, late = 0, resyncs = 0, cycles = 0;
  double bus_load = 0;
  std::string fault;
};

template <typename View>
RunResult run_one(const View& model, const Joints& start, const katana::Task& task,
                  const Options& o, bool keep_trace, std::string* trace_text, std::string* paths,
                  katana::PlotData* plot, int run_index) {
  ServoParams servos[katana::kJoints];
  for (int j = 0; j < katana::kJoints; ++j)
    servos[j] = servo_params(katana::kArm, j + 1, start[static_cast<std::size_t>(j)]);
  RigOptions options;
  options.seed = o.seed;
  const double duration_s = o.duration_s;
  options.trace_capacity = keep_trace ? static_cast<std::size_t>(duration_s * 14000) : 0;
  VirtualRig<katana::kJoints, View> rig(options, servos, controller_config(katana::kArm), model);
  if (!o.push.empty()) {
    const int joint = static_cast<int>(o.push[0]);
    rig.add_push(joint - 1, ExternalPush{static_cast<std::uint64_t>(o.push[1] * 1e6), o.push[2], 0,
                                         kPushDurationUs});
  }
  const double tolerance_m = o.tolerance_m;
  const std::uint64_t push_from_us =
      o.push.empty() ? 0 : static_cast<std::uint64_t>(o.push[1] * 1e6);
  const std::uint64_t push_until_us =
      o.push.empty() ? 0 : push_from_us + kPushDurationUs + kPushRecoveryUs;
  CommandedAcceleration<katana::kJoints> acceleration;
  RunResult r;
  char buf[160];
  if (plot != nullptr) {
    if (run_index > 1) plot->tool_paths += "\n\n";  // a new gnuplot data set per run
    plot->starts.push_back(katana::forward(start.data()).tool);
  }
  rig.run_until(static_cast<std::uint64_t>(duration_s * 1e6), [&](std::uint64_t t) {
    // Only while following the field: a fault's controlled stop is no field.
    if (rig.controller().state() == ControllerState::kRunning)
      acceleration.observe(rig.controller(), t, t >= push_from_us && t < push_until_us);
    if (t % 10000 != 0) return;  // sample the arm every 10 ms
    double q[katana::kJoints];
    rig.angles(q);
    const double clearance = katana::clearance_m(task, q);
    r.min_clearance_m = std::fmin(r.min_clearance_m, clearance);
    const Eigen::Vector3d tool = katana::forward(q).tool;
    const double error = (tool - task.target_m).norm();
    if (error > tolerance_m)
      r.settle_s = -1;
    else if (r.settle_s < 0)
      r.settle_s = static_cast<double>(t) * 1e-6;
    if (paths != nullptr) {
      std::snprintf(buf, sizeof buf, "%d,%.3f,%.6f,%.6f,%.6f,%.6f\n", run_index,
                    static_cast<double>(t) * 1e-6, tool.x(), tool.y(), tool.z(), clearance);
      *paths += buf;
    }
    if (plot != nullptr) {
      std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f\n", tool.x(), tool.y(), tool.z());
      plot->tool_paths += buf;
      if (run_index == 1) {
        std::snprintf(buf, sizeof buf, "%.3f", static_cast<double>(t) * 1e-6);
        plot->joints += buf;
        for (int j = 0; j < katana::kJoints; ++j) {
          std::snprintf(buf, sizeof buf, " %.6f", q[j]);
          plot->joints += buf;
        }
        for (int j = 0; j < katana::kJoints; ++j) {
          std::snprintf(buf, sizeof buf, " %.6f", rig.controller().reference_rad(j));
          plot->joints += buf;
        }
        plot->joints += '\n';
      }
    }
  });
  double q[katana::kJoints];
  rig.angles(q);
  r.final_error_m = (katana::forward(q).tool - task.target_m).norm();
  r.converged = r.final_error_m <= tolerance_m;
  r.acceleration = acceleration.largest();
  r.acceleration_overall = acceleration.largest_overall();
  r.violations = rig.monitor().violations();
  r.late = rig.controller().stats().late_feedback;
  r.resyncs = rig.controller().stats().resyncs;
  r.cycles = rig.controller().stats().cycles;
  r.bus_load = static_cast<double>(rig.bus().stats().busy_ns) / (duration_s * 1e9);
  if (rig.controller().fault().reason != ControllerFault::kNone) {
    char text[256];
    rig.controller().describe_fault(text, sizeof text);
    r.fault = text;
  }
  if (keep_trace && trace_text != nullptr) *trace_text = rig.trace()->to_candump("vcan0");
  return r;
}

/// The largest commanded joint acceleration against the demos' largest: what the arm feels of
/// the field's jumps (at 1 kHz a velocity jump of dv commands dv / 1 ms).
void print_acceleration(double largest, double overall, double demos, bool push) {
  if (!(demos > 0)) demos = std::numeric_limits<double>::quiet_NaN();  // demos at rest: no ratio
  std::printf(
      "summary: largest commanded joint acceleration %.2f rad/s^2 = %.1f x the demos' largest "
      "(%.3f rad/s^2)",
      largest, largest / demos, demos);
  if (push) std::printf(", outside the push and the %llu ms after it", kPushRecoveryUs / 1000ull);
  std::printf("\n");
  if (push)
    std::printf("summary: with the push: %.2f rad/s^2 = %.1f x\n", overall, overall / demos);
}

template <typename View>
int run_all(const View& model, const Scenario& scenario, const Options& o) {
  const std::vector<Joints>& starts = scenario.starts;
  const double clearance_required = o.clearance_m;
  std::string trace_text, paths = "run,t,x,y,z,clearance\n";
  katana::PlotData plot;
  katana::PlotData* plot_ptr = o.plots.empty() ? nullptr : &plot;
  int failures = 0;
  double worst_clearance = 1e9, worst_error = 0, load = 0, acceleration = 0, overall = 0;
  std::uint64_t late = 0, cycles = 0;
  std::printf("%-4s %-7s %9s %10s %8s %9s %6s  %s\n", "run", "start", "error.m", "clear.m",
              "settle.s", "viol", "late", "fault");
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const bool first = i == 0;
    const RunResult r =
        run_one(model, starts[i], scenario.task, o, first && !o.trace.empty(), &trace_text,
                o.paths.empty() ? nullptr : &paths, plot_ptr, static_cast<int>(i + 1));
    const bool ok = r.converged && r.min_clearance_m >= clearance_required && r.violations == 0 &&
                    r.fault.empty();
    failures += ok ? 0 : 1;
    worst_clearance = std::fmin(worst_clearance, r.min_clearance_m);
    worst_error = std::fmax(worst_error, r.final_error_m);
    load = std::fmax(load, r.bus_load);
    acceleration = std::fmax(acceleration, r.acceleration);
    overall = std::fmax(overall, r.acceleration_overall);
    late += r.late;
    cycles += r.cycles;
    std::printf("%-4zu %-7s %9.4f %10.4f %8.2f %9llu %6llu  %s%s\n", i + 1,
                static_cast<int>(i) < scenario.demo_count ? "demo" : "random", r.final_error_m,
                r.min_clearance_m, r.settle_s, static_cast<unsigned long long>(r.violations),
                static_cast<unsigned long long>(r.late), r.fault.empty() ? "-" : r.fault.c_str(),
                ok ? "" : "   <- FAIL");
  }
  if (!o.trace.empty()) bmds::model::write_file_atomically(o.trace, trace_text);
  if (!o.paths.empty()) bmds::model::write_file_atomically(o.paths, paths);
  std::printf(
      "summary: %zu runs, %d failed; worst final error %.4f m (tolerance %.3f m), worst "
      "clearance %.4f m (required %.3f m)\n",
      starts.size(), failures, worst_error, o.tolerance_m, worst_clearance, clearance_required);
  std::printf(
      "summary: %llu control cycles at 1 kHz, %llu late feedback samples, bus load %.1f %%\n",
      static_cast<unsigned long long>(cycles), static_cast<unsigned long long>(late), 100.0 * load);
  print_acceleration(acceleration, overall, scenario.demo_acceleration, !o.push.empty());
  if (!o.trace.empty()) std::printf("trace (run 1, candump log): %s\n", o.trace.c_str());
  if (!o.paths.empty()) std::printf("tool paths (CSV): %s\n", o.paths.c_str());
  if (plot_ptr != nullptr) {
    const std::vector<std::string> figures = katana::write_plots(o.plots, plot, scenario.task);
    std::printf("plots (gnuplot): %s %s\n", figures[0].c_str(), figures[1].c_str());
  }
  return failures == 0 ? 0 : 1;
}

/// The runs of the scenario: every demo start, then random starts near them.
std::vector<Joints> all_starts(const std::vector<Joints>& demo_starts, const Options& o) {
  std::vector<Joints> starts = demo_starts;
  const std::size_t demo_count = demo_starts.size();
  bmds::Random<bmds::SplitMix64> rng(o.seed + 1000);
  for (int i = 0; i < o.random_starts; ++i) {
    Joints q = demo_starts[static_cast<std::size_t>(i) % demo_count];
    for (int j = 0; j < katana::kJoints; ++j) {
      double& v = q[static_cast<std::size_t>(j)];
      v = std::fmin(std::fmax(v + rng.uniform(-0.05, 0.05), katana::kMinAngleRad[j] + 0.05),
                    katana::kMaxAngleRad[j] - 0.05);
    }
    starts.push_back(q);
  }
  return starts;
}

/// Runs a model file's packed arrays through a fixed-dimension view of capacity MaxK (the
/// evaluator's per-call log-density scratch on the stack; a generated header sizes it exactly).
template <int MaxK>
int run_packed(const bmds::model::PackedModel& packed, const Scenario& scenario, const Options& o) {
  using View = bmds::ModelView<double, katana::kJoints, MaxK>;
  const View view = bmds::view_as<View>(packed.view());
  return run_all(view, scenario, o);
}

/// The smallest of a few capacities that holds the model's K: 16 Gaussians take 128 B of stack
/// per call in the 1 kHz loop, where the trainer's capacity of 2,048 would take 16 KB.
int run_sized(const bmds::model::PackedModel& packed, const Scenario& scenario, const Options& o) {
  const int k = packed.num_gaussians;
  if (k <= 16) return run_packed<16>(packed, scenario, o);
  if (k <= 64) return run_packed<64>(packed, scenario, o);
  if (k <= 256) return run_packed<256>(packed, scenario, o);
  return run_packed<bmds::model::kPackedMaxK>(packed, scenario, o);
}

/// Runs the scenario with the model --model names (none: a linear attractor to the demos' end).
int run_scenario(const Options& o) {
  std::vector<Joints> demo_starts;
  Joints end{};
  Scenario scenario;
  read_demo_starts(o.demos, demo_starts, end, scenario.demo_acceleration);
  scenario.demo_count = static_cast<int>(demo_starts.size());
  scenario.starts = all_starts(demo_starts, o);
  std::printf("katana scenario: %d demo starts + %d random starts, %.1f s each\n",
              scenario.demo_count, o.random_starts, o.duration_s);
  if (o.model == "generated") {
#if defined(BMDS_KATANA_MODEL_HEADER)
    namespace generated = BMDS_KATANA_MODEL_NAMESPACE;
    static_assert(generated::kDim == katana::kJoints, "the Katana scenario needs a 6-D model");
    std::printf("generated model %s: %d Gaussians\n", generated::kModelSha256,
                generated::kNumGaussians);
    return run_all(generated::kModel, scenario, o);
#else
    bad_input(
        "--model generated: this build has no generated header (configure with "
        "-DBMDS_KATANA_MODEL=model.json)");
#endif
  }
  if (!o.model.empty()) {
    const bmds::model::ModelFile model = bmds::model::read_model_file(o.model);
    if (model.dim != katana::kJoints)
      bad_input(o.model + ": dim is " + std::to_string(model.dim) +
                ", the Katana scenario needs 6 (joint space)");
    const bmds::model::PackedModel packed = bmds::model::pack_model(model);
    std::printf("model %s: %d Gaussians\n", o.model.c_str(), packed.num_gaussians);
    return run_sized(packed, scenario, o);
  }
  const LinearAttractorModel<katana::kJoints> attractor(end.data(), 1.5);
  std::printf("no --model: linear joint-space attractor (ignores the obstacle)\n");
  return run_all(attractor, scenario, o);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The Katana obstacle scenario closed-loop on the virtual CAN bus. Exit 0 when "
      "every run converged within the tolerance, kept the clearance, commanded nothing "
      "outside the limits and raised no fault; 1 otherwise; 2 for bad input."};
  Options o;
  add_options(app, o);
  if (const std::optional<int> exit = cli::parse(app, argc, argv, [&] { check_options(o); }))
    return *exit;
  try {
    return run_scenario(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bmds_katana_sim: %s\n", e.what());
    return 2;
  }
}
