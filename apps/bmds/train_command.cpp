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
#include "bmds/trainer/patterns.hpp"
#include "bmds/trainer/train.hpp"
#include "commands.hpp"
#include "train_options.hpp"

namespace bmds::app {
namespace {

struct TrainCommand {
  std::vector<std::string> inputs;
  std::string output;
  TrainOptions options;
};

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
            << (r.patterns.size() > 1 ? "  patterns: " + trainer::describe_groups(r.patterns) +
                                            " (one chain of Gaussians each, from G^1)\n"
                                      : std::string())
            << "  e_bar = " << r.e_bar << " (mean of square roots; literal form " << r.e_bar_literal
            << "), e_max = " << r.e_max << ", initial " << r.e_bar_initial << "\n"
            << "  merges: " << r.merges.accepted << " accepted of " << r.merges.attempts
            << " attempts; rejected by accuracy " << rej.accuracy << ", (b) " << rej.b << ", (c) "
            << rej.c << ", (d2) " << rej.d2 << ", convergence " << rej.convergence << "\n"
            << "  validation on " << r.validation.points << " fresh points: (a) "
            << (r.validation.a ? "holds" : "FAILS") << ", (b) " << v.b.failed << " failed of "
            << v.b.checked << " (" << r.validation.b_rim_points
            << " more in D's rim, not required), (c) " << v.c.failed << " failed of " << v.c.checked
            << ", (d2) " << v.d2.failed << " failed of " << v.edge_points << " edge points, (e) "
            << (r.validation.e ? "holds" : "FAILS") << "\n"
            << "  certificate: " << (r.certificate.holds ? "holds" : "DOES NOT HOLD") << " ((b) at "
            << r.certificate.b_failed << " validation points, the initial model at "
            << r.certificate.b_allowed << "; " << r.certificate.b_new
            << " where the initial model holds)"
            << (r.certificate.holds ? "" : ": " + r.certificate.reason) << "\n"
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
  auto opt = std::make_shared<TrainCommand>();
  CLI::App* cmd = app.add_subcommand(
      "train",
      "Learn a stable DS from demonstrations (.mat LASA files or .csv) with Binary Merging");
  cmd->add_option("inputs", opt->inputs, "Demonstration files (.mat or .csv)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->output, "Model file to write (JSON, bmds-model v1)")
      ->required();
  add_train_options(*cmd, opt->options);
  cmd->callback([opt, &commands] {
    commands.run = [opt]() -> int {
      try {
        // Usage and the output are checked before anything is read or trained.
        resolve_train_options(opt->options);
        model::check_output_path(opt->output, opt->inputs);
        const trainer::Demonstrations demos = select_demos(
            trainer::load_demonstrations(opt->inputs, opt->options.load), opt->options.demos);
        const trainer::ProgressFn progress = [opt](const std::string& line) {
          if (!opt->options.quiet) std::cerr << "bmds train: " << line << "\n";
        };
        trainer::TrainingResult result = trainer::train(demos, opt->options.params, progress);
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
