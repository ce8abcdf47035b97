// `bmds train INPUT... -o model.json`: Algorithm 1 on demonstrations from .mat/.csv files.
#include <iomanip>
#include <iostream>

#include "bmds/model/atomic_write.hpp"
#include "bmds/model/input_error.hpp"
#include "bmds/model/model_file.hpp"
#include "bmds/model/read_file.hpp"
#include "bmds/model/sha256.hpp"
#include "bmds/trainer/input_limits.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "bmds/trainer/train.hpp"
#include "commands.hpp"

namespace bmds::app {
namespace {

struct TrainOptions {
  std::vector<std::string> inputs;
  std::string output;
  trainer::TrainParameters params;
  trainer::LoadOptions load;
  double dt = 0.0;
  double e_max = 0.0;
  double b_core = 0.0;
  const CLI::Option* dt_given = nullptr;  ///< options without a default: set only when given
  const CLI::Option* e_max_given = nullptr;
  const CLI::Option* b_core_given = nullptr;
  bool retry_changed = false;
  bool never_retry = false;
  bool no_repair = false;
  std::vector<int> demos;  ///< 1-based selection over all loaded demos; empty = all
  bool quiet = false;
};

// Keeps the demos listed (1-based, in the order of the input files); empty keeps all.
trainer::Demonstrations select_demos(trainer::Demonstrations all, const std::vector<int>& picks) {
  if (picks.empty()) return all;
  if (picks.size() > all.size()) {
    throw model::InputError("--demos", 0, "",
                            std::to_string(picks.size()) + " picks, more than the " +
                                std::to_string(all.size()) + " demonstrations the inputs hold");
  }
  trainer::Demonstrations out;
  for (int pick : picks) {
    if (pick < 1 || pick > static_cast<int>(all.size())) {
      throw model::InputError("--demos", 0, "",
                              "demo " + std::to_string(pick) + " does not exist (the inputs hold " +
                                  std::to_string(all.size()) + " demonstrations)");
    }
    out.push_back(all[static_cast<size_t>(pick - 1)]);
  }
  return out;
}

std::string file_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

nlohmann::json describe_input(const std::vector<std::string>& paths) {
  model::Sha256 hash;
  nlohmann::json files = nlohmann::json::array();
  for (const std::string& path : paths) {
    hash.update(model::read_file(path, trainer::kMaxInputFileBytes));
    files.push_back(file_name(path));
  }
  return {{"files", files}, {"sha256", hash.hex_digest()}};
}

void print_summary(const trainer::TrainingResult& result, const std::string& output) {
  const trainer::TrainingReport& r = result.report;
  const trainer::CheckCounts& v = r.validation.counts;
  const trainer::RejectionCounts& rej = r.merges.rejections;
  std::cout << std::setprecision(4) << "bmds train: wrote " << output << "\n"
            << "  K = " << r.K << " Gaussians (initial " << r.K_initial << ")\n"
            << "  e_bar = " << r.e_bar << " (mean of square roots; literal form " << r.e_bar_literal
            << "), e_max = " << r.e_max << ", initial " << r.e_bar_initial << "\n"
            << "  merges: " << r.merges.accepted << " accepted of " << r.merges.attempts
            << " attempts; rejected by accuracy " << rej.accuracy << ", (b) " << rej.b << ", (c) "
            << rej.c << ", (d2) " << rej.d2 << "\n"
            << "  validation on " << r.validation.points << " fresh points: (a) "
            << (r.validation.a ? "holds" : "FAILS") << ", (b) " << v.b.failed << " failed of "
            << v.b.checked << " (" << r.validation.b_rim_points
            << " more in D's rim, not required), (c) " << v.c.failed << " failed of " << v.c.checked
            << ", (d2) " << v.d2.failed << " failed of " << v.edge_points << " edge points, (e) "
            << (r.validation.e ? "holds" : "FAILS") << "\n"
            << "  convergence: " << r.convergence.converged << "/" << r.convergence.starts
            << " starts reach the target (slowest " << r.convergence.slowest_s
            << " s), D in/out switches " << r.convergence.domain_switches << "\n"
            << "  max|eig(A^1)| = " << r.a1_spectral_radius
            << " (Euler step must stay below 2/that)\n"
            << "  wall time " << result.seconds << " s\n";
  for (const std::string& w : result.warnings) std::cerr << "bmds train: warning: " << w << "\n";
}

}  // namespace

void add_train_command(CLI::App& app, Commands& commands) {
  auto opt = std::make_shared<TrainOptions>();
  trainer::TrainParameters& p = opt->params;
  CLI::App* cmd = app.add_subcommand(
      "train",
      "Learn a stable DS from demonstrations (.mat LASA files or .csv) with Binary Merging");
  cmd->add_option("inputs", opt->inputs, "Demonstration files (.mat or .csv)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->output, "Model file to write (JSON, bmds-model v1)")
      ->required();
  cmd->add_option("--samples,-T", p.num_samples, "T: aligned samples per demonstration")
      ->capture_default_str();
  cmd->add_option("--restarts,-R", p.restarts,
                  "Random merge orders tried; the fewest Gaussians win")
      ->capture_default_str();
  cmd->add_option("--seed", p.seed, "Seed of the merge order and the check set")
      ->capture_default_str();
  opt->e_max_given = cmd->add_option(
      "--e-max", opt->e_max, "Absolute accuracy bound (default max(0.2, 1.15 x initial e_bar))");
  auto* retry =
      cmd->add_flag("--retry-changed", opt->retry_changed,
                    "Retry a rejected pair once a neighbour of it has merged (default in d <= 2)");
  cmd->add_flag("--no-retry-changed", opt->never_retry,
                "Never retry a rejected pair (default in d > 2)")
      ->excludes(retry);
  opt->b_core_given =
      cmd->add_option("--b-core", opt->b_core,
                      "(b) is required where p >= this x min p over the training points; --alpha's "
                      "value: everywhere in D (default 1 in d <= 2, alpha in d > 2)");
  cmd->add_flag("--literal-error", p.literal_error_gate,
                "Gate on the literal Eq. 3 form (sqrt of the mean)");
  cmd->add_option("--alpha", p.alpha, "Domain D: delta = alpha x min p over training points")
      ->capture_default_str();
  cmd->add_option("--rho-x", p.rho_x, "Sxx regularization (x L) when N > d")->capture_default_str();
  cmd->add_option("--rho-x-few", p.rho_x_few, "Sxx regularization (x L) when N <= d")
      ->capture_default_str();
  cmd->add_option("--rho-v", p.rho_v, "Svv regularization (x v_max)")->capture_default_str();
  cmd->add_option("--r", p.r, "Weight of the direction term of Eq. 3")->capture_default_str();
  cmd->add_option("--q", p.q, "Weight of the magnitude term of Eq. 3")->capture_default_str();
  cmd->add_option("--eps", p.eps, "eps of Eq. 3")->capture_default_str();
  cmd->add_option("--start-speed", p.start_speed_fraction,
                  "Drop leading samples slower than this x peak speed")
      ->capture_default_str();
  cmd->add_option("--grid", p.grid_per_side, "Check mesh per side (d <= 2)")->capture_default_str();
  cmd->add_option("--check-points", p.check_points, "Check set size (d > 2)")
      ->capture_default_str();
  cmd->add_option("--validation-points", p.validation_points,
                  "Fresh points for the final validation")
      ->capture_default_str();
  opt->dt_given =
      cmd->add_option("--dt", opt->dt, "Sample period [s] for CSV files without a t column");
  cmd->add_option("--end-tolerance", opt->load.end_tolerance_rel,
                  "Demo end points may differ by this x box diagonal")
      ->capture_default_str();
  cmd->add_option("--demos", opt->demos,
                  "Use only these demos (1-based, over all inputs), e.g. --demos 1,2,3")
      ->delimiter(',');
  cmd->add_option("--pattern-similarity", p.pattern_similarity,
                  "Demos whose velocity directions agree less than this (mean cosine) are "
                  "different patterns: refused")
      ->capture_default_str();
  cmd->add_flag("--no-repair", opt->no_repair,
                "Refuse an initial model that fails a stability condition, as in the paper "
                "(default: raise the regularization of the Gaussians involved, step by step)");
  cmd->add_flag("-q,--quiet", opt->quiet, "No progress lines on stderr");
  cmd->callback([opt, &commands] {
    commands.run = [opt]() -> int {
      if (opt->dt_given->count() > 0) opt->load.dt = opt->dt;
      opt->params.repair = !opt->no_repair;
      if (opt->e_max_given->count() > 0) opt->params.e_max = opt->e_max;
      if (opt->b_core_given->count() > 0) opt->params.b_core = opt->b_core;
      if (opt->retry_changed || opt->never_retry) opt->params.context_keys = opt->retry_changed;
      try {
        // Usage and the output are checked before anything is read or trained.
        trainer::check_parameters(opt->params);
        trainer::check_load_options(opt->load);
        model::check_output_path(opt->output, opt->inputs);
        const trainer::Demonstrations demos =
            select_demos(trainer::load_demonstrations(opt->inputs, opt->load), opt->demos);
        const trainer::ProgressFn progress = [opt](const std::string& line) {
          if (!opt->quiet) std::cerr << "bmds train: " << line << "\n";
        };
        trainer::TrainingResult result = trainer::train(demos, opt->params, progress);
        result.model.input = describe_input(opt->inputs);
        model::write_model_file(opt->output, result.model);
        print_summary(result, opt->output);
        return 0;
      } catch (const model::InputError& e) {
        std::cerr << "bmds train: error: " << e.what() << "\n";
        return 2;
      } catch (const trainer::TrainingError& e) {
        std::cerr << "bmds train: training failed: " << e.what() << "\n";
        return 1;
      }
    };
  });
}

}  // namespace bmds::app
