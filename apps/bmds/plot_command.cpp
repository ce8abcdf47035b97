// `bmds plot MODEL [DEMOS...] -o FIGURE.png`: one model's field as streamlines, its domain D
// shaded and its target, with the demonstrations and roll-outs from their starts when given
// (evaluation/plots.hpp, the benchmark's figures; the field through the runtime's evaluator).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bmds/evaluation/bm_model.hpp"
#include "bmds/evaluation/plots.hpp"
#include "bmds/model/input_error.hpp"
#include "bmds/model/model_file.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "commands.hpp"

namespace bmds::app {
namespace {

namespace fs = std::filesystem;

struct PlotArgs {
  std::string model;
  std::vector<std::string> demos;
  std::string output;
  double enlarge = 0.5;
  double dt = 0.0;
};

int run_plot(const PlotArgs& args) {
  const model::ModelFile file = model::read_model_file(args.model);
  if (file.dim != 2) {
    throw model::InputError(
        args.model, 0, "dim",
        "bmds plot draws 2-D models only; this one has d = " + std::to_string(file.dim));
  }
  trainer::LoadOptions load;
  if (args.dt > 0.0) load.dt = args.dt;
  evaluation::ShapePlot plot;
  if (!args.demos.empty()) plot.demos = trainer::load_demonstrations(args.demos, load);
  for (const auto& demo : plot.demos) {
    if (demo.pos.rows() != file.dim) {
      throw model::InputError(demo.source, 0, "pos", "dimension differs from the model's");
    }
  }
  const fs::path output = args.output.empty()
                              ? fs::path(args.model).filename().replace_extension(".png")
                              : fs::path(args.output);
  if (output.extension() != ".png") {
    throw model::InputError(output.string(), 0, "", "the figure's name must end in .png");
  }
  const evaluation::BmModel bm(file);
  plot.shape = output.stem().string();
  plot.title = fs::path(args.model).filename().string() +
               ": d = 2, K = " + std::to_string(bm.size()) +
               (plot.demos.empty() ? std::string()
                                   : ", " + std::to_string(plot.demos.size()) + " demonstrations");
  plot.target = file.target;
  plot.box = evaluation::enlarge(
      plot.demos.empty() ? evaluation::model_box(file) : evaluation::demos_box(plot.demos),
      args.enlarge);
  plot.models = {&bm};
  const fs::path dir = output.has_parent_path() ? output.parent_path() : fs::path(".");
  evaluation::plot_shape(dir.string(), plot);
  const fs::path stem = dir / plot.shape;
  std::cout << "bmds plot: wrote " << stem.string() << ".png and " << stem.string()
            << ".svg (gnuplot script " << stem.string() << ".gp, its data in " << stem.string()
            << "/)\n";
  return 0;
}

}  // namespace

void add_plot_command(CLI::App& app, Commands& commands) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plot",
      "Draw a 2-D model: its field as streamlines, the domain D shaded, the target, and the "
      "demonstrations with roll-outs from their starts when given (PNG and SVG, by gnuplot)");
  cmd->add_option("model", args->model, "model file (bmds-model JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("demos", args->demos, "demonstration files (.mat, .csv), as for bmds train")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output,
                  "figure to write, FILE.png (+ FILE.svg, FILE.gp, FILE/); default: the model's "
                  "name with .png, in the current folder");
  cmd->add_option("--enlarge", args->enlarge,
                  "plotted area: the demos' box (else the model's) grown by this fraction")
      ->capture_default_str();
  cmd->add_option("--dt", args->dt, "sample period [s] for CSV demos without a t column");
  cmd->callback([args, &commands] { commands.run = [args] { return run_plot(*args); }; });
}

}  // namespace bmds::app
