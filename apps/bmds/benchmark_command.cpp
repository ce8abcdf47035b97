// `bmds benchmark --lasa DIR`: Table I of the paper on the LASA dataset, every method on every
// shape under the paper's and the LASA train/test protocol (evaluation/benchmark.hpp).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bmds/evaluation/benchmark.hpp"
#include "bmds/evaluation/bm_trainer.hpp"
#include "bmds/evaluation/lasa.hpp"
#include "bmds/model/atomic_write.hpp"
#include "bmds/model/input_error.hpp"
#include "commands.hpp"

namespace bmds::app {
namespace {

struct BenchmarkArgs {
  std::string lasa_dir;
  std::string out_dir = "benchmark";
  std::vector<std::string> shapes;
  std::vector<std::string> methods = {"BM", "GMR-EM", "LWPR", "DMP"};
  bool no_plots = false;
  unsigned long seed = 1;
  int default_k = 8;
  bool paper_field = false;
};

// The run's options as a command line, for the report's header (no paths: they are the
// machine's, not the result's).
std::string command_line(const BenchmarkArgs& args) {
  std::string out = "bmds benchmark";
  if (!args.shapes.empty()) {
    out += " --shapes";
    for (const auto& s : args.shapes) out += " " + s;
  }
  out += " --methods";
  for (const auto& m : args.methods) out += " " + m;
  out += " --default-k " + std::to_string(args.default_k) + " --seed " + std::to_string(args.seed);
  if (args.paper_field) out += " --paper-field";
  if (args.no_plots) out += " --no-plots";
  return out;
}

int run_benchmark(const BenchmarkArgs& args) {
  const auto dir = evaluation::find_lasa_mat_dir(args.lasa_dir);
  if (!dir) {
    throw model::InputError(args.lasa_dir.empty() ? "$BMDS_LASA_DIR" : args.lasa_dir, 0, "--lasa",
                            "LASA dataset not found (give --lasa or set BMDS_LASA_DIR)");
  }
  evaluation::BenchmarkOptions o;
  o.lasa_dir = *dir;
  o.shapes = args.shapes;
  o.out_dir = args.out_dir;
  o.methods = args.methods;
  trainer::TrainParameters bm_params;  // the defaults of docs/interpretation.md
  bm_params.seed = args.seed;
  bm_params.smooth_field = !args.paper_field;
  o.bm_trainer = evaluation::make_bm_trainer(bm_params);
  o.default_k = args.default_k;
  o.plots = !args.no_plots;
  o.seed = args.seed;
  std::error_code ec;
  if (std::filesystem::equivalent(args.out_dir, *dir, ec)) {
    throw model::InputError(args.out_dir, 0, "-o", "is the LASA folder: it would be written into");
  }
  o.command = command_line(args);
  std::filesystem::create_directories(args.out_dir);
  const evaluation::BenchmarkResult result = evaluation::run_benchmark(o);
  const std::filesystem::path out(args.out_dir);
  model::write_file_atomically((out / "benchmark.md").string(),
                               evaluation::benchmark_markdown(result));
  model::write_file_atomically((out / "benchmark.csv").string(), evaluation::benchmark_csv(result));
  std::cout << evaluation::benchmark_summary(result);
  std::cout << "tables: " << (out / "benchmark.md").string() << ", "
            << (out / "benchmark.csv").string() << "\n";
  return 0;
}

}  // namespace

void add_benchmark_command(CLI::App& app, Commands& commands) {
  auto args = std::make_shared<BenchmarkArgs>();
  CLI::App* cmd = app.add_subcommand(
      "benchmark",
      "Table I on LASA: BM, GMR-EM, LWPR and DMP on every shape; paper protocol (all demos, "
      "e_bar, size, stability) and train/test protocol (demos 1-4 / 5-7: RMSE, e_dot, DTWD). "
      "Writes benchmark.md, benchmark.csv and plots/ into the output folder.");
  cmd->add_option("--lasa", args->lasa_dir,
                  "LASA folder (the mat/ folder or its parent; default: $BMDS_LASA_DIR)");
  cmd->add_option("-o,--out", args->out_dir, "output folder")->capture_default_str();
  cmd->add_option("--shapes", args->shapes, "only these shapes (file stems)");
  cmd->add_option("--methods", args->methods, "methods to run")->capture_default_str();
  cmd->add_option("--default-k", args->default_k, "GMR-EM's K when BM is not run or fails")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_flag("--paper-field", args->paper_field,
                "train BM with the paper's field (bmds train --paper-field), as in Table I");
  cmd->add_flag("--no-plots", args->no_plots, "skip the gnuplot figures");
  cmd->add_option("--seed", args->seed, "seed of EM, LWPR shuffling, perturbed starts")
      ->capture_default_str();
  cmd->callback([args, &commands] { commands.run = [args] { return run_benchmark(*args); }; });
}

}  // namespace bmds::app
