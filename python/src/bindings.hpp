// The parts of the Python module `bmds`, each registered by its own file.
#pragma once

#include <pybind11/pybind11.h>

namespace bmds::python {

namespace py = pybind11;

void add_demonstrations(py::module_& m);  // Demonstration, load_lasa, load_csv, example_demos
void add_model(py::module_& m);           // Model: load, save, velocity, rollout, codegen
void add_train(py::module_& m);           // train(demos, **options)

/// A JSON value as the Python object json.loads makes of it (dicts, lists, floats exactly).
py::object to_python(const std::string& json_text);

/// Raises bmds.InputError with exactly this message (e.g. the command line parser's).
[[noreturn]] void raise_input_error(const std::string& message);

}  // namespace bmds::python
