// `bmds example -o DIR_OR_FILE [--seed N] [--demos N]`: writes the bundled example
// demonstrations (a noisy quarter spiral into the origin) as CSV, so that the main job runs
// without the LASA dataset.
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "bmds/model/atomic_write.hpp"
#include "bmds/trainer/example_demonstrations.hpp"
#include "commands.hpp"

namespace bmds::app {
namespace {

struct ExampleOptions {
  std::string output;
  std::uint64_t seed = 1;
  int demos = 5;
};

int run_example(const ExampleOptions& options) {
  std::string path = options.output;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    path = (std::filesystem::path(path) / "example.csv").string();
  }
  model::check_output_path(path, {});
  const trainer::Demonstrations demos =
      trainer::make_example_demonstrations(options.seed, options.demos);
  trainer::write_demonstrations_csv(demos, path);
  Eigen::Index samples = 0;
  for (const auto& demo : demos) samples += demo.pos.cols();
  std::cerr << "bmds example: wrote " << demos.size() << " demonstrations (" << samples
            << " samples, d = 2, seed " << options.seed << ") to " << path << "\n";
  std::cout << path << "\n";
  return 0;
}

}  // namespace

void add_example_command(CLI::App& app, Commands& commands) {
  auto options = std::make_shared<ExampleOptions>();
  CLI::App* sub = app.add_subcommand(
      "example",
      "Write the bundled example demonstrations (noisy 2-D quarter spiral ending at the origin, "
      "columns demo,t,x1,x2,v1,v2; docs/input-formats.md) as a CSV file");
  sub->add_option("-o,--output", options->output,
                  "Output CSV file, or an existing directory (then DIR/example.csv)")
      ->required();
  sub->add_option("--seed", options->seed, "Seed of the noise and the start points")
      ->capture_default_str();
  sub->add_option("--demos", options->demos, "Number of demonstrations")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  sub->callback(
      [options, &commands] { commands.run = [options] { return run_example(*options); }; });
}

}  // namespace bmds::app
