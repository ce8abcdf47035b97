// `bmds verify MODEL.json`: the model validator of `bmds codegen`, then the stability verifier
// (evaluation/verifier.hpp) through the runtime's Eq. 10 evaluator. Exit 0 when the certificate
// holds and every start converges, 1 otherwise, 2 for a malformed model or bad usage.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bmds/evaluation/bm_model.hpp"
#include "bmds/evaluation/field_metrics.hpp"
#include "bmds/evaluation/lasa.hpp"
#include "bmds/evaluation/verifier.hpp"
#include "bmds/model/input_error.hpp"
#include "bmds/model/validate_model.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "commands.hpp"
#include "option_checks.hpp"

namespace bmds::app {
namespace {

struct VerifyArgs {
  std::string model;
  std::vector<std::string> demos;
  std::string lasa_shape;
  std::string lasa_dir;
  double enlarge = 0.5;
  double dt_s = 0.0;  ///< used when dt_given
  double time_limit_s = 60.0;
  double tolerance = 0.0;  ///< used when tolerance_given
  const CLI::Option* dt_given = nullptr;
  const CLI::Option* tolerance_given = nullptr;
  int grid = 16;
  int fine_grid = 64;
  int random_starts = 256;
  unsigned long seed = 1;
};

// The figures `bmds benchmark` reports per model (a report, not a check).
void print_feel(const evaluation::BmModel& model, const trainer::Demonstrations& demos,
                const Eigen::VectorXd& target) {
  for (const auto& d : demos) {
    if (d.vel.cols() != d.pos.cols() || d.time.size() != d.pos.cols() || d.pos.cols() < 2) {
      std::cout << "what a robot feels: not measured (" << d.source
                << " carries no velocities or time stamps)\n";
      return;
    }
  }
  const evaluation::Box box = evaluation::demos_box(demos);
  const evaluation::FieldMetrics fm = evaluation::measure_robot_feel(model, demos, box, target);
  std::cout << "what a robot feels, over the demonstrations' box x3, relative to their peak speed "
               "and acceleration: speed at most "
            << fm.max_speed << " x, velocity jump between states 1e-4 L apart at most "
            << fm.max_jump << " x, acceleration along " << fm.rollouts << " roll-outs at most "
            << fm.max_acceleration << " x\n";
}

// Bounds the work per start (and its recorded path): 10^7 steps of a K = 10 model are ~10 s.
constexpr double kMaxStepsPerStart = 1e7;

int run_verify(const VerifyArgs& args) {
  const model::ModelFile file = model::read_model_file(args.model);
  // The validator `bmds codegen` runs, with its defaults: a model it refuses as malformed is
  // refused here too (exit 2); a certificate that does not hold is a failed check (exit 1).
  model::ValidationOptions validation;
  validation.require_certificate = false;
  const model::ValidationReport checks = model::validate_model(file, args.model, validation);
  const evaluation::BmModel model(file);
  trainer::Demonstrations demos;
  if (!args.lasa_shape.empty()) {
    const auto dir = evaluation::find_lasa_mat_dir(args.lasa_dir);
    if (!dir) {
      throw model::InputError(args.lasa_dir.empty() ? "$BMDS_LASA_DIR" : args.lasa_dir, 0,
                              "--lasa-dir",
                              "LASA dataset not found (give --lasa-dir or set BMDS_LASA_DIR)");
    }
    demos = evaluation::read_lasa_mat(
        (std::filesystem::path(*dir) / (args.lasa_shape + ".mat")).string());
  }
  if (!args.demos.empty()) {  // .mat or .csv, as `bmds train` reads them
    const auto more = trainer::load_demonstrations(args.demos, trainer::LoadOptions{});
    demos.insert(demos.end(), more.begin(), more.end());
  }
  for (const auto& demo : demos) {
    if (demo.pos.rows() != file.dim) {
      throw model::InputError(demo.source, 0, "pos", "dimension differs from the model's");
    }
  }
  evaluation::VerifyOptions o;
  const char* box_source = demos.empty() ? "model" : "demonstrations";
  o.box = evaluation::enlarge(
      demos.empty() ? evaluation::model_box(file) : evaluation::demos_box(demos), args.enlarge);
  o.target = file.target;
  o.dt_s = args.dt_given->count() > 0 ? args.dt_s : evaluation::default_verify_dt(file);
  o.time_limit_s = args.time_limit_s;
  if (o.time_limit_s / o.dt_s > kMaxStepsPerStart) {
    throw model::InputError("options", 0, "--time-limit",
                            std::to_string(o.time_limit_s / o.dt_s) +
                                " Euler steps per start (--time-limit / --dt), above the limit "
                                "of " +
                                std::to_string(kMaxStepsPerStart));
  }
  o.tolerance = args.tolerance_given->count() > 0 ? args.tolerance : 0.0;
  o.coarse_grid = args.grid;
  o.fine_grid = args.fine_grid;
  o.random_starts = args.random_starts;
  o.seed = args.seed;
  std::cout << "bmds verify " << args.model << ": K = " << model.size() << ", d = " << file.dim
            << ", box from the " << box_source << " enlarged by " << 100.0 * args.enlarge << "%\n";
  if (checks.certificate_problem.empty()) {
    std::cout << "certificate (the checks of bmds codegen): holds\n";
  } else {
    std::cout << "FAIL certificate (the checks of bmds codegen; codegen refuses this model): "
              << checks.certificate_problem << "\n";
  }
  const evaluation::VerifyReport report = evaluation::verify(model, o);
  std::cout << evaluation::format_report(report, o);
  if (!demos.empty()) print_feel(model, demos, file.target);
  return report.passed() && checks.certificate_problem.empty() ? 0 : 1;
}

}  // namespace

void add_verify_command(CLI::App& app, Commands& commands) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "verify",
      "Stability verifier: integrates the model (runtime Eq. 10 evaluator, explicit Euler) from a "
      "16x16 and a 64x64 grid and from random starts over the demonstrations' bounding box "
      "enlarged by 50%; reports convergence, spurious attractors, limit cycles and the slowest "
      "start; first it validates the model as bmds codegen does. Exit 1 if any start fails or the "
      "certificate does not hold, 2 for a malformed model.");
  cmd->add_option("model", args->model, "model file (bmds-model JSON)")->required();
  cmd->add_option("--demos", args->demos, "demonstration files (.mat, .csv) giving the box");
  cmd->add_option("--lasa-shape", args->lasa_shape, "LASA shape name giving the box (e.g. GShape)");
  cmd->add_option("--lasa-dir", args->lasa_dir,
                  "LASA folder (the mat/ folder or its parent; default: $BMDS_LASA_DIR)");
  cmd->add_option("--enlarge", args->enlarge, "box growth, fraction of its size")
      ->check(finite_in(0.0, 10.0))
      ->capture_default_str();
  args->dt_given = cmd->add_option("--dt", args->dt_s,
                                   "Euler step [s] (default: 0.1 / max |A^k|_F, at most 0.05)")
                       ->check(finite_in(1e-6, 10.0));
  cmd->add_option("--time-limit", args->time_limit_s, "per start [s]")
      ->check(finite_in(0.0, 1e5, true))
      ->capture_default_str();
  args->tolerance_given =
      cmd->add_option("--tolerance", args->tolerance,
                      "convergence radius around the target (default: 1e-3 of the box diagonal)")
          ->check(finite_in(0.0, 1e15, true));
  cmd->add_option("--grid", args->grid, "coarse grid per axis (d <= 2)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--fine-grid", args->fine_grid, "fine grid per axis (d = 2; 0 skips)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_option("--random", args->random_starts, "random starts in the box")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of the random starts")->capture_default_str();
  cmd->callback([args, &commands] { commands.run = [args] { return run_verify(*args); }; });
}

}  // namespace bmds::app
