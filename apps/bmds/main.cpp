// `bmds`: the command-line tool. Each subcommand lives in its own file and registers here.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <new>

#include "bmds/model/input_error.hpp"
#include "bmds/model/printable.hpp"

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "bmds: Binary Merging (Khansari-Zadeh & Billard, ICRA 2010) - learn stable GMM dynamical "
      "systems from demonstrations, generate malloc-free C++ for them, run them on a robot."};
  app.set_version_flag("--version", "bmds " BMDS_VERSION_STRING);
  app.require_subcommand(1);
  bmds::app::Commands commands;
  bmds::app::register_commands(app, commands);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  // Bad input and usage are InputErrors (file, line, field, value). Anything else is a bug:
  // said so, never passed off as a message about the input.
  try {
    return commands.run();
  } catch (const bmds::model::InputError& e) {
    std::cerr << "bmds: error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "bmds: error: out of memory (inputs within the limits of "
                 "docs/input-formats.md should not need this much: please report the command)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "bmds: internal error (please report the command): "
              << bmds::model::printable(e.what(), 200) << "\n";
    return 2;
  }
}
