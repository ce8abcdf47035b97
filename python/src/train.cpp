// bmds.train(demos, **options): Algorithm 1 on Python demonstrations with the options of
// `bmds train`, parsed by the command line's own option table (apps/bmds/train_options.hpp),
// so names, defaults, ranges and messages are the tool's. Returns a bmds.Model whose report
// (a dict) is the training report of the model file.
#include <pybind11/stl.h>

#include <algorithm>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "bmds/model/model_file.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "bmds/trainer/train.hpp"
#include "model_handle.hpp"
#include "train_options.hpp"

namespace bmds::python {
namespace {

// keyword=value as command-line arguments: e_max=0.3 -> --e-max 0.3; True -> the flag;
// False -> --no-<name> when the tool has that flag, else nothing (the flag's default); a list ->
// 1,2,3.
std::vector<std::string> arguments_of(const py::kwargs& options, const CLI::App& parser) {
  std::vector<std::string> args;
  for (const auto& item : options) {
    std::string name = py::str(item.first);
    if (name == "dt") {
      raise_input_error(
          "dt: the sample period of CSV files belongs to bmds.load_csv(path, dt=...)");
    }
    for (char& c : name) c = c == '_' ? '-' : c;
    const py::handle value = item.second;
    if (value.is_none()) continue;
    if (py::isinstance<py::bool_>(value)) {
      // repair=True where the tool has only --no-repair: the default, no argument.
      const bool negated_only = parser.get_option_no_throw("--" + name) == nullptr &&
                                parser.get_option_no_throw("--no-" + name) != nullptr;
      if (value.cast<bool>() && !negated_only) {
        args.push_back("--" + name);
      } else if (!value.cast<bool>() && parser.get_option_no_throw("--no-" + name) != nullptr) {
        args.push_back("--no-" + name);
      }
      continue;
    }
    args.push_back("--" + name);
    if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
      std::string joined;
      for (const auto& element : value)
        joined += (joined.empty() ? "" : ",") + std::string(py::str(element));
      args.push_back(joined);
    } else {
      args.push_back(py::str(value));
    }
  }
  return args;
}

ModelHandle train(const trainer::Demonstrations& demos, const py::kwargs& kwargs) {
  app::TrainOptions options;
  CLI::App parser{"bmds.train"};
  app::add_train_options(parser, options);
  std::vector<std::string> args = arguments_of(kwargs, parser);
  std::reverse(args.begin(), args.end());  // CLI11 takes the vector last argument first
  try {
    parser.parse(args);
  } catch (const CLI::ParseError& e) {
    raise_input_error(e.what());
  }
  app::resolve_train_options(options);
  trainer::check_demonstrations(demos, options.load);
  const trainer::Demonstrations selected = app::select_demos(demos, options.demos);
  const bool quiet = options.quiet;
  const trainer::ProgressFn progress = [quiet](const std::string& line) {
    if (quiet) return;
    py::gil_scoped_acquire gil;
    py::module_::import("sys").attr("stderr").attr("write")("bmds train: " + line + "\n");
  };
  trainer::TrainingResult result;
  {
    py::gil_scoped_release release;
    result = trainer::train(selected, options.params, progress);
  }
  for (const std::string& w : result.warnings) {
    py::module_::import("warnings").attr("warn")("bmds train: " + w);
  }
  // The model file's input: the demonstrations' sources (there are no input files to hash).
  nlohmann::json sources = nlohmann::json::array();
  for (const trainer::Demonstration& d : selected) sources.push_back(d.source);
  result.model.input = {{"demonstrations", sources}};
  std::string text = model::model_file_text(result.model);
  return ModelHandle(std::move(result.model), std::move(text), "trained model");
}

}  // namespace

void add_train(py::module_& m) {
  // Positional-only: `demos` is also an option (the selection, demos=[1, 2]).
  m.def("train", &train, py::arg("demonstrations"), py::pos_only(),
        "Learns a stable dynamical system from the demonstrations (Binary Merging, Algorithm 1) "
        "with the options of `bmds train` (--e-max as e_max=..., --no-retry-changed as "
        "retry_changed=False, --demos 1,2 as demos=[1, 2], quiet=True for no progress); returns "
        "a bmds.Model, its training report in model.report. Raises bmds.InputError for bad "
        "input or options and bmds.TrainingError when no model can be trained, with the tool's "
        "messages.");
}

}  // namespace bmds::python
