#include "commands.hpp"

namespace bmds::app {

void add_train_command(CLI::App& app, Commands& commands);
void add_example_command(CLI::App& app, Commands& commands);
void add_codegen_command(CLI::App& app, Commands& commands);
void add_verify_command(CLI::App& app, Commands& commands);
void add_benchmark_command(CLI::App& app, Commands& commands);
void add_plot_command(CLI::App& app, Commands& commands);

void register_commands(CLI::App& app, Commands& commands) {
  add_train_command(app, commands);
  add_example_command(app, commands);
  add_codegen_command(app, commands);
  add_verify_command(app, commands);
  add_benchmark_command(app, commands);
  add_plot_command(app, commands);
}

}  // namespace bmds::app
